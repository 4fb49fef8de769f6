#include "mrmp/dds/dds.h"

namespace mrmp::dds {

DdsError::DdsError(const std::string& what, dds_return_t code)
    : std::runtime_error(what + ": " + dds_strretcode(code)), code_(code) {}

dds_entity_t check(dds_entity_t rc, const char* what) {
  if (rc < 0) throw DdsError(what, rc);
  return rc;
}

void Entity::reset() {
  if (handle_ > 0) dds_delete(handle_);
  handle_ = 0;
}

Qos::Qos() : qos_(dds_create_qos()) {}
Qos::~Qos() {
  dds_delete_qos(qos_);
}
Qos::Qos(const Qos& o) : qos_(dds_create_qos()) {
  dds_copy_qos(qos_, o.qos_);
}
Qos& Qos::operator=(const Qos& o) {
  if (this != &o) dds_copy_qos(qos_, o.qos_);
  return *this;
}

Qos& Qos::reliable(std::chrono::milliseconds max_blocking) {
  dds_qset_reliability(qos_, DDS_RELIABILITY_RELIABLE, DDS_MSECS(max_blocking.count()));
  return *this;
}
Qos& Qos::best_effort() {
  dds_qset_reliability(qos_, DDS_RELIABILITY_BEST_EFFORT, 0);
  return *this;
}
Qos& Qos::transient_local() {
  dds_qset_durability(qos_, DDS_DURABILITY_TRANSIENT_LOCAL);
  return *this;
}
Qos& Qos::volatile_durability() {
  dds_qset_durability(qos_, DDS_DURABILITY_VOLATILE);
  return *this;
}
Qos& Qos::keep_last(int depth) {
  dds_qset_history(qos_, DDS_HISTORY_KEEP_LAST, depth);
  return *this;
}
Qos& Qos::resource_limits(int max_samples, int max_instances, int max_samples_per_instance) {
  dds_qset_resource_limits(qos_, max_samples, max_instances, max_samples_per_instance);
  return *this;
}
Qos& Qos::keep_all(int max_samples, int max_samples_per_instance) {
  dds_qset_history(qos_, DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
  dds_qset_resource_limits(qos_, max_samples, DDS_LENGTH_UNLIMITED, max_samples_per_instance);
  return *this;
}
Qos& Qos::durability_service_keep_last(int depth) {
  dds_qset_durability_service(qos_, 0, DDS_HISTORY_KEEP_LAST, depth, DDS_LENGTH_UNLIMITED,
                              DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  return *this;
}
Qos& Qos::liveliness_automatic(std::chrono::milliseconds lease) {
  dds_qset_liveliness(qos_, DDS_LIVELINESS_AUTOMATIC, DDS_MSECS(lease.count()));
  return *this;
}

Qos& Qos::partitions(const std::vector<std::string>& names) {
  std::vector<const char*> ps;
  for (const std::string& n : names) ps.push_back(n.c_str());
  dds_qset_partition(qos_, static_cast<uint32_t>(ps.size()), ps.empty() ? nullptr : ps.data());
  return *this;
}

Participant::Participant(dds_domainid_t domain)
    : Entity(check(dds_create_participant(domain, nullptr, nullptr), "create participant")) {}

Publisher::Publisher(const Participant& p, const std::vector<std::string>& partitions)
    : Entity(check(dds_create_publisher(p.get(), Qos().partitions(partitions).get(), nullptr),
                   "create publisher")) {}

Subscriber::Subscriber(const Participant& p, const std::vector<std::string>& partitions)
    : Entity(check(dds_create_subscriber(p.get(), Qos().partitions(partitions).get(), nullptr),
                   "create subscriber")) {}

uint32_t publication_matched(dds_entity_t writer) {
  dds_publication_matched_status_t st{};
  if (dds_get_publication_matched_status(writer, &st) < 0) return 0;
  return st.current_count;
}

namespace {

std::string guid_hex(const dds_guid_t& g) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (unsigned char b : g.v) {
    out += digits[b >> 4];
    out += digits[b & 15];
  }
  return out;
}

template <class Handles, class Data>
std::set<std::string> matched_participants(dds_entity_t e, Handles handles, Data data) {
  std::set<std::string> out;
  dds_instance_handle_t ih[256];
  const dds_return_t n = handles(e, ih, 256);
  for (dds_return_t i = 0; i < n && i < 256; ++i) {
    if (dds_builtintopic_endpoint_t* ep = data(e, ih[i])) {
      out.insert(guid_hex(ep->participant_key));
      dds_builtintopic_free_endpoint(ep);
    }
  }
  return out;
}

}  // namespace

std::string participant_of_publication(dds_entity_t reader, dds_instance_handle_t publication) {
  dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader, publication);
  if (!ep) return "";
  std::string out = guid_hex(ep->participant_key);
  dds_builtintopic_free_endpoint(ep);
  return out;
}

std::set<std::string> matched_reader_participants(dds_entity_t writer) {
  return matched_participants(writer, dds_get_matched_subscriptions,
                              dds_get_matched_subscription_data);
}

std::set<std::string> matched_writer_participants(dds_entity_t reader) {
  return matched_participants(reader, dds_get_matched_publications,
                              dds_get_matched_publication_data);
}

uint32_t subscription_matched(dds_entity_t reader) {
  dds_subscription_matched_status_t st{};
  if (dds_get_subscription_matched_status(reader, &st) < 0) return 0;
  return st.current_count;
}

ReadCondition::ReadCondition(const Entity& reader, uint32_t mask)
    : Entity(check(dds_create_readcondition(reader.get(), mask), "create read condition")) {}

GuardCondition::GuardCondition(const Participant& p)
    : Entity(check(dds_create_guardcondition(p.get()), "create guard condition")) {}
void GuardCondition::trigger() const {
  dds_set_guardcondition(get(), true);
}
void GuardCondition::clear() const {
  dds_set_guardcondition(get(), false);
}

WaitSet::WaitSet(const Participant& p)
    : Entity(check(dds_create_waitset(p.get()), "create waitset")) {}

void WaitSet::attach(const Entity& condition, dds_attach_t token) const {
  check(dds_waitset_attach(get(), condition.get(), token), "attach to waitset");
}

std::vector<dds_attach_t> WaitSet::wait(std::chrono::nanoseconds timeout) const {
  dds_attach_t triggered[16];
  const dds_return_t n = dds_waitset_wait(get(), triggered, 16, timeout.count());
  if (n <= 0) return {};
  return std::vector<dds_attach_t>(triggered, triggered + std::min<dds_return_t>(n, 16));
}

}  // namespace mrmp::dds
