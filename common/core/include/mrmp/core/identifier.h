// Identifiers: the names of workspaces, robots, robot models, teams, requests,
// clients and servers, on the wire and in workspace documents. They end up in
// file names and log lines, so every one follows one pattern, checked before
// anything is stored.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace mrmp {

// The longest identifier (the wire's Ident is string<64>).
constexpr size_t kMaxIdentifierLength = 64;

// The pattern, for messages and docs.
constexpr const char* kIdentifierRule =
    "1 to 64 characters from letters, digits and '._-', not starting with '.'";

// True if `id` is 1 to 64 characters of [A-Za-z0-9._-], not starting with '.'.
bool is_identifier(std::string_view id);

// Why `value`, the `what` of something (e.g. "workspace"), is not an
// identifier; nullopt when it is. With `optional`, empty is allowed.
std::optional<std::string> identifier_problem(std::string_view what, std::string_view value,
                                              bool optional = false);

}  // namespace mrmp
