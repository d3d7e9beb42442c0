// The recorder: every topic of the domain to a trial log on disk (record), and a trial
// log back onto the bus (replay). See core/layout.hpp for the layout.
#pragma once

#include <string>
#include <vector>

#include "common/config/config.hpp"
#include "common/dds/qos.hpp"
#include "common/dds/topics.hpp"
#include "common/runtime/runtime.hpp"

namespace cohelm::recorder {

struct Config {
  std::string output_dir{"runs/recordings"};  ///< parent folder of recordings made without --out
  double flush_period_s{0.5};                 ///< [0.05, 1] s
  bool fsync{false};                          ///< also fdatasync on every flush (survives power loss)
  int camera_every_n{1};                      ///< [0, 1000]; 0 records no frames
  bool mcap{true};                            ///< also write recording.mcap (see README)
  dds::QosConfig qos;
  dds::topics::Names topics;
};
void describe(config::Binder& b, Config& c);

/// Command-line options beyond the common ones.
struct Options {
  std::string out;                         ///< --out DIR (default output_dir/<stamp>)
  std::vector<std::string> meta_configs;   ///< --meta-config NAME=PATH: a service's config file to store
  std::vector<std::string> meta;           ///< --meta KEY=VALUE: free annotations (seed, participant, mode)
  std::string replay;                      ///< --replay DIR: publish a recording instead
  double rate_factor{1.0};                 ///< replay speed
  std::vector<std::string> replay_topics;  ///< only these topics (default: all recorded)
  std::string source{"auto"};              ///< replay from "mcap", "csv", or "auto" (mcap when present)
};

int run_record(runtime::Context& ctx, const Config& cfg, const Options& o);
int run_replay(runtime::Context& ctx, const Config& cfg, const Options& o);

}  // namespace cohelm::recorder
