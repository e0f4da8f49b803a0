#include "protocol/ParticipantAdmission.hpp"

#include <algorithm>

#include "base/Error.hpp"
#include "protocol/PrintableText.hpp"
#include "protocol/RemoteParticipant.hpp"

namespace flexdie {

ParticipantAdmission::ParticipantAdmission(const SceneParameters& scene, std::string run_id,
                                           std::string output_folder)
    : scene_name_(scene.name),
      handshake_timeout_s_(scene.numerics.handshake_timeout_s),
      reply_timeout_s_(scene.numerics.reply_timeout_s),
      run_id_(std::move(run_id)),
      output_folder_(std::move(output_folder)) {
  for (const auto& p : scene.participants) roles_.push_back(p.role);
}

// The run id is checked first and never echoed: a stranger learns neither the token nor the
// scene's roles.
std::string ParticipantAdmission::refusal(const wire::Hello& hello) const {
  if (hello.run_id() != run_id_)
    return "run id '" + printableText(hello.run_id(), 64) +
           "' is not this run's (start the participant with the --run-id the coupler printed)";
  const auto missing = missingRoles();
  const std::string role = printableText(hello.role(), 64);
  if (std::find(missing.begin(), missing.end(), hello.role()) == missing.end())
    return admitted_.count(hello.role())
               ? "role '" + role + "' connected twice"
               : "role '" + role + "' is not a participant of scene '" + scene_name_ + "'";
  if (restore_files_.count(hello.role()) && !hello.saves_state())
    return "participant '" + role + "' (" + printableText(hello.software(), 64) +
           ") does not support checkpoints: it cannot restart from " +
           restore_files_.at(hello.role()) + " (run the scene anew without --restart)";
  return {};
}

std::string ParticipantAdmission::admit(std::unique_ptr<Channel> channel) {
  wire::Envelope e;
  try {
    e = channel->receive(handshake_timeout_s_);
  } catch (const UserError& malformed) {  // not an Envelope, another version or sender, ...
    return malformed.what();
  } catch (const PeerLost& lost) {
    return lost.what();
  }
  if (!e.has_hello()) return "'" + channel->peer() + "' did not start with Hello";
  const auto& hello = e.hello();
  if (const std::string refused = refusal(hello); !refused.empty()) {
    wire::Envelope abort;
    abort.mutable_abort()->set_reason(refused);
    try {
      channel->send(abort, 0);
    } catch (const PeerLost&) {
    }
    return "handshake refused: " + refused;
  }
  channel->setPeerShape(
      {hello.interface_dofs(), static_cast<unsigned>(hello.geometry().points_size() / 2), true});
  wire::Envelope welcome;
  welcome.mutable_welcome()->set_run_id(run_id_);
  welcome.mutable_welcome()->set_output_folder(output_folder_);
  if (const auto file = restore_files_.find(hello.role()); file != restore_files_.end())
    welcome.mutable_welcome()->set_restore_file(file->second);
  channel->send(welcome, 0);
  admitted_[hello.role()] = std::make_unique<RemoteParticipant>(
      std::move(channel), hello.role(), hello.software(), reply_timeout_s_, hello.saves_state());
  return {};
}

void ParticipantAdmission::admitAll(std::vector<std::unique_ptr<Channel>> channels) {
  for (auto& channel : channels)
    if (const std::string dropped = admit(std::move(channel)); !dropped.empty())
      throw UserError(dropped);
  if (!complete()) throw UserError("participant '" + missingRoles().front() + "' never said Hello");
}

std::vector<std::string> ParticipantAdmission::missingRoles() const {
  std::vector<std::string> missing;
  if (handed_out_) return missing;
  for (const auto& role : roles_)
    if (!admitted_.count(role)) missing.push_back(role);
  return missing;
}

std::vector<std::unique_ptr<ParticipantLink>> ParticipantAdmission::participants() {
  FLEXDIE_ASSERT(complete(), "participants() before every role was admitted");
  std::vector<std::unique_ptr<ParticipantLink>> links;
  for (const auto& role : roles_) links.push_back(std::move(admitted_.at(role)));
  admitted_.clear();
  handed_out_ = true;
  return links;
}

void ParticipantAdmission::abortAll(const std::string& reason) noexcept {
  for (auto& [role, participant] : admitted_) participant->abort(0, reason, "");
}

}  // namespace flexdie
