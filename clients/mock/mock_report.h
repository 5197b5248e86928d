#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "clients/mock/mock_session.h"

namespace conav::mock {

/// `sessions` mock sessions at once on `stub`, each on a thread of its own (session 0 keeps its
/// trajectory and tree when `trace_first`); progress on stderr unless `quiet`.
std::vector<MockResult> run_mock_sessions(v1::CoNav::Stub& stub, const geometry::Scenario& scenario,
                                          const MockOptions& options, std::size_t sessions,
                                          bool trace_first, bool quiet);

/// conav-mock's report: one line a session and a total (JSON with `json`), a figure of
/// session 0's run to `svg` when set. Returns the exit code: 0 when every session reached the
/// goal without collision. @throws std::runtime_error when the figure cannot be written.
int report_mock(const std::vector<MockResult>& results, const geometry::Scenario& scenario,
                const std::string& svg, bool json);

}  // namespace conav::mock
