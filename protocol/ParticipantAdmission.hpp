// The handshake (docs/protocol.md, "Sequence"): each participant's first message on its channel
// is Hello; the coupler checks its run id (the run token, protocol/RunToken.hpp) and role (one of
// the scene's, not connected yet) and answers at once with Welcome (run id, output folder). A
// channel whose first message is not a valid Hello of a missing role with the coupler's run id is
// dropped, never obeyed: admit() returns why (a well-formed Hello is answered with Abort naming
// the refusal first, without the coupler's run id), and the handshake goes on waiting for the
// scene's roles. An admitted participant becomes a RemoteParticipant, its channel sized by its
// Hello (n interface DOFs, m points; also its message size limit). The run starts when every role
// of the scene is admitted.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "base/ParticipantLink.hpp"
#include "base/SceneParameters.hpp"
#include "protocol/Channel.hpp"

namespace flexdie {

class ParticipantAdmission {
 public:
  ParticipantAdmission(const SceneParameters& scene, std::string run_id, std::string output_folder);

  // Receives one participant's Hello (waiting up to numerics.handshake_timeout_s) and answers.
  // Returns "" when the participant is admitted, else why its channel was dropped.
  std::string admit(std::unique_ptr<Channel> channel);
  // A restart: each role's Welcome names its state file (role -> path); a participant whose
  // Hello says it has no checkpoints is then refused, naming its role.
  void setRestoreFiles(std::map<std::string, std::string> files) {
    restore_files_ = std::move(files);
  }
  // admit() for each channel (in one process: a dropped channel is an error), then checks that
  // every role arrived.
  void admitAll(std::vector<std::unique_ptr<Channel>> channels);
  bool complete() const { return missingRoles().empty(); }
  std::vector<std::string> missingRoles() const;  // in the scene's order
  // The admitted participants in the scene's order, once complete(); they leave the admission.
  std::vector<std::unique_ptr<ParticipantLink>> participants();
  // Tells every participant admitted and not yet handed out that the run stops (best effort).
  void abortAll(const std::string& reason) noexcept;

 private:
  std::string refusal(const wire::Hello& hello) const;

  std::vector<std::string> roles_;  // the scene's, in its order
  std::string scene_name_;
  double handshake_timeout_s_;
  double reply_timeout_s_;
  std::string run_id_;
  std::string output_folder_;
  std::map<std::string, std::string> restore_files_;
  std::map<std::string, std::unique_ptr<ParticipantLink>> admitted_;
  bool handed_out_ = false;
};

}  // namespace flexdie
