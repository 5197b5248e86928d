#pragma once

namespace conav::testing {

/// A TCP port on 127.0.0.1 that was free a moment ago (bound to port 0, then closed): for a
/// server the test starts (PostgreSQL, nginx) that cannot report the port it took.
int free_loopback_port();

}  // namespace conav::testing
