// One process, the same classes: the coupler in the calling thread and each participant on a
// thread of its own, either called directly (Direct: LocalParticipant, no channel, no wire
// format) or through the protocol (RemoteParticipant and ParticipantClient) over in-memory
// channels, ZeroMQ inproc:// sockets or ZeroMQ ipc:// sockets (the three-process run's transport
// without the process boundary). Used by the tests (the exactness checks against three processes
// and the monolithic references), the overhead benchmark and for debugging.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "base/CoupledParticipant.hpp"
#include "base/SceneParameters.hpp"

namespace flexdie {

class InterfaceSolveObserver;

enum class InProcessTransport { Direct, Memory, ZmqInproc, ZmqIpc };

// Runs the scene to its end; returns the number of increments. Rethrows the first failure.
// `observer` (optional) sees every interface solve (Coupler::setObserver).
long runInProcess(const SceneParameters& scene,
                  const std::vector<std::pair<std::string, CoupledParticipant*>>& participants,
                  InProcessTransport transport, const std::string& output_folder,
                  InterfaceSolveObserver* observer = nullptr);

}  // namespace flexdie
