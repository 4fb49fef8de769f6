// RAII wrappers of Cyclone DDS C handles (dds_entity_t, dds_qos_t) and typed
// readers and writers over idlc-generated types. Every entity is deleted when
// its wrapper goes; deleting a participant deletes what it contains, so
// wrappers own their handle until moved from.
#pragma once

#include <dds/dds.h>

#include <chrono>
#include <cstdint>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace mrmp::dds {

// A DDS call failed; `code` is its dds_return_t.
class DdsError : public std::runtime_error {
 public:
  DdsError(const std::string& what, dds_return_t code);
  dds_return_t code() const { return code_; }

 private:
  dds_return_t code_;
};

// Returns `rc` if it is a handle or success, else throws DdsError naming `what`.
dds_entity_t check(dds_entity_t rc, const char* what);

class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t handle) : handle_(handle) {}
  ~Entity() { reset(); }
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  Entity(Entity&& o) noexcept : handle_(std::exchange(o.handle_, 0)) {}
  Entity& operator=(Entity&& o) noexcept {
    if (this != &o) {
      reset();
      handle_ = std::exchange(o.handle_, 0);
    }
    return *this;
  }
  dds_entity_t get() const { return handle_; }
  explicit operator bool() const { return handle_ > 0; }
  void reset();

 private:
  dds_entity_t handle_ = 0;
};

// A dds_qos_t with chainable setters.
class Qos {
 public:
  Qos();
  ~Qos();
  Qos(const Qos& o);
  Qos& operator=(const Qos& o);
  const dds_qos_t* get() const { return qos_; }

  Qos& reliable(std::chrono::milliseconds max_blocking = std::chrono::milliseconds(1000));
  Qos& best_effort();
  Qos& transient_local();
  Qos& volatile_durability();
  Qos& keep_last(int depth);
  // KEEP_ALL bounded by resource limits (samples in all, per instance).
  Qos& keep_all(int max_samples, int max_samples_per_instance);
  // Bounds a reader's (or writer's) cache: samples in all, instances, samples per instance.
  Qos& resource_limits(int max_samples, int max_instances, int max_samples_per_instance);
  Qos& durability_service_keep_last(int depth);
  Qos& liveliness_automatic(std::chrono::milliseconds lease);
  // The PARTITION policy of a publisher or subscriber (names may be
  // wildcards on a subscriber: "mrmp.ws.*"). Empty: the default partition.
  Qos& partitions(const std::vector<std::string>& names);

 private:
  dds_qos_t* qos_;
};

class Participant : public Entity {
 public:
  // The domain comes from CYCLONEDDS_URI (its <Domain id>) unless given.
  explicit Participant(dds_domainid_t domain = DDS_DOMAIN_DEFAULT);
};

// Binds a C++ name to an idlc topic descriptor; specialized in topics.h.
template <class T>
struct TopicTraits;

template <class T>
class Topic : public Entity {
 public:
  Topic(const Participant& p, const Qos& qos)
      : Entity(check(dds_create_topic(p.get(), TopicTraits<T>::descriptor(), TopicTraits<T>::name(),
                                      qos.get(), nullptr),
                     TopicTraits<T>::name())) {}
};

uint32_t publication_matched(dds_entity_t writer);
uint32_t subscription_matched(dds_entity_t reader);

// Participant GUIDs (hex): of the writer of a sample a reader received, of
// the readers a writer is matched with, of the writers a reader is matched
// with. A participant that died stays matched until its lease expires, so
// "matched" alone does not say that a live peer is there.
std::string participant_of_publication(dds_entity_t reader, dds_instance_handle_t publication);
std::set<std::string> matched_reader_participants(dds_entity_t writer);
std::set<std::string> matched_writer_participants(dds_entity_t reader);

// A publisher or subscriber in `partitions` (the default partition when
// empty); writers and readers made under it inherit them.
class Publisher : public Entity {
 public:
  Publisher(const Participant& p, const std::vector<std::string>& partitions);
};
class Subscriber : public Entity {
 public:
  Subscriber(const Participant& p, const std::vector<std::string>& partitions);
};

// `parent`: a participant (the default partition), or a Publisher.
template <class T>
class Writer : public Entity {
 public:
  Writer(const Entity& parent, const Topic<T>& t, const Qos& qos)
      : Entity(
            check(dds_create_writer(parent.get(), t.get(), qos.get(), nullptr), "create writer")) {}
  void write(const T& sample) const { check(dds_write(get(), &sample), "write"); }
  dds_return_t try_write(const T& sample) const { return dds_write(get(), &sample); }
  void unregister(const T& key_sample) const { dds_unregister_instance(get(), &key_sample); }
  uint32_t matched() const { return publication_matched(get()); }
};

// `parent`: a participant (the default partition), or a Subscriber.
template <class T>
class Reader : public Entity {
 public:
  Reader(const Entity& parent, const Topic<T>& t, const Qos& qos)
      : Entity(
            check(dds_create_reader(parent.get(), t.get(), qos.get(), nullptr), "create reader")) {}

  // Takes every sample available; calls f(const T&, const dds_sample_info_t&)
  // for each one with valid data. Returns how many were taken.
  template <class F>
  int take(F&& f) const {
    return drain(true, std::forward<F>(f));
  }
  // Like take(), but leaves the samples in the reader.
  template <class F>
  int read(F&& f) const {
    return drain(false, std::forward<F>(f));
  }
  uint32_t matched() const { return subscription_matched(get()); }

 private:
  // Returns the loan even if f throws.
  struct Loan {
    dds_entity_t reader;
    void** buffers;
    int32_t n;
    ~Loan() {
      if (n > 0) dds_return_loan(reader, buffers, n);
    }
  };
  template <class F>
  int drain(bool take, F&& f) const {
    constexpr int kBatch = 32;
    int total = 0;
    for (;;) {
      void* buffers[kBatch] = {nullptr};
      dds_sample_info_t infos[kBatch];
      const int32_t n = take ? dds_take(get(), buffers, infos, kBatch, kBatch)
                             : dds_read(get(), buffers, infos, kBatch, kBatch);
      if (n <= 0) return total;
      Loan loan{get(), buffers, n};
      for (int32_t i = 0; i < n; ++i) {
        if (infos[i].valid_data) f(*static_cast<const T*>(buffers[i]), infos[i]);
      }
      total += n;
      if (n < kBatch || !take) return total;
    }
  }
};

class ReadCondition : public Entity {
 public:
  explicit ReadCondition(const Entity& reader, uint32_t mask = DDS_ANY_STATE);
};

class GuardCondition : public Entity {
 public:
  explicit GuardCondition(const Participant& p);
  void trigger() const;
  void clear() const;
};

class WaitSet : public Entity {
 public:
  explicit WaitSet(const Participant& p);
  void attach(const Entity& condition, dds_attach_t token) const;
  // Tokens of the conditions that triggered; empty on timeout.
  std::vector<dds_attach_t> wait(std::chrono::nanoseconds timeout) const;
};

}  // namespace mrmp::dds
