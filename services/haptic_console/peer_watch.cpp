#include "services/haptic_console/peer_watch.hpp"

#include <array>
#include <cstring>

#include "common/dds/error.hpp"

namespace cohelm::haptic_console {

PeerWatch::PeerWatch(const dds::Participant& pp, std::string entity_name)
    : reader_(dds::check(dds_create_reader(pp.handle(), DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr, nullptr),
                         "dds_create_reader(DCPSParticipant)")),
      name_(std::move(entity_name)) {}

PeerWatch::~PeerWatch() { dds_delete(reader_); }

bool PeerWatch::present() {
  constexpr std::size_t kBatch = 32;
  std::array<void*, kBatch> buf{};
  std::array<dds_sample_info_t, kBatch> info{};
  // Only alive instances; read, not take, so every call sees all of them. One batch per
  // call: more than 32 participants of a cohelm deployment would be a surprise, and a miss
  // here only shows "NOT RECORDING" until a later call.
  const dds_return_t n = dds_read_mask(reader_, buf.data(), info.data(), kBatch, kBatch,
                                       DDS_ANY_SAMPLE_STATE | DDS_ANY_VIEW_STATE | DDS_ALIVE_INSTANCE_STATE);
  if (n <= 0) return false;
  bool found = false;
  for (dds_return_t i = 0; i < n && !found; ++i) {
    if (!info[static_cast<std::size_t>(i)].valid_data) continue;
    const auto* p = static_cast<const dds_builtintopic_participant_t*>(buf[static_cast<std::size_t>(i)]);
    char* name = nullptr;
    if (p->qos != nullptr && dds_qget_entity_name(p->qos, &name) && name != nullptr) {
      found = name_ == name;
      dds_free(name);
    }
  }
  dds_return_loan(reader_, buf.data(), n);
  return found;
}

}  // namespace cohelm::haptic_console
