// One process, the same classes: the coupler in the calling thread, each participant in a thread
// of its own, joined by in-memory channels, by ZeroMQ inproc:// sockets or by ZeroMQ ipc://
// sockets (the three-process run's transport without the process boundary). Used by the tests
// (the exactness check against three processes and the monolithic reference), the overhead
// benchmark and for debugging.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "base/CoupledParticipant.hpp"
#include "base/SceneParameters.hpp"

namespace flexdie {

enum class InProcessTransport { Memory, ZmqInproc, ZmqIpc };

// Runs the scene to its end; returns the number of increments. Rethrows the first failure.
long runInProcess(const SceneParameters& scene,
                  const std::vector<std::pair<std::string, CoupledParticipant*>>& participants,
                  InProcessTransport transport, const std::string& output_folder);

}  // namespace flexdie
