// This build installed into a directory, as `cmake --install --prefix
// /usr/local` with DESTDIR: bin/morphogrid, the systemd units and the
// example configuration under <root>/usr/local, the prefix the units
// name.
#pragma once

#include <string>

namespace mg::testing {

// Returns "" or what failed (the install's output).
std::string install_into(const std::string& root);

}  // namespace mg::testing
