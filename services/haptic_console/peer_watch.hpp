// Whether a participant of a given name is alive on the bus, from DDS discovery (the
// built-in DCPSParticipant topic and the ENTITY_NAME every cohelm service's participant
// carries: "cohelm/<service>", common/runtime). The console uses it for the HUD's recording
// indicator: a live "cohelm/recorder" participant records every topic (recorder/README.md).
// A recorder that exits cleanly disappears at once; a killed one when its participant lease
// runs out (Cyclone's default 10 s). DDS thread only.
#pragma once

#include <dds/dds.h>

#include <string>

#include "common/dds/participant.hpp"

namespace cohelm::haptic_console {

class PeerWatch {
 public:
  /// Throws dds::DdsError when the built-in reader cannot be made.
  PeerWatch(const dds::Participant& pp, std::string entity_name);
  ~PeerWatch();
  PeerWatch(const PeerWatch&) = delete;
  PeerWatch& operator=(const PeerWatch&) = delete;

  /// Reads (does not take) the discovered participants: true when one alive carries the name.
  bool present();

 private:
  dds_entity_t reader_{0};
  std::string name_;
};

}  // namespace cohelm::haptic_console
