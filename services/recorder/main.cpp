#include "services/recorder/recorder_node.hpp"

int main(int argc, char** argv) {
  using namespace cohelm;
  recorder::Options o;
  return runtime::service_main<recorder::Config>(
      argc, argv, "recorder", &recorder::describe,
      [&](runtime::Context& ctx, const recorder::Config& cfg) {
        return o.replay.empty() ? recorder::run_record(ctx, cfg, o) : recorder::run_replay(ctx, cfg, o);
      },
      [&](CLI::App& app) {
        app.add_option("--out", o.out, "recording folder (default: <output_dir>/<UTC stamp>)");
        app.add_option("--meta-config", o.meta_configs,
                       "NAME=PATH of a service config to store in meta.json");
        app.add_option("--meta", o.meta,
                       "KEY=VALUE annotation stored in meta.json (seed, participant, mode, ...)");
        app.add_option("--replay", o.replay, "publish the recording in DIR instead of recording");
        app.add_option("--rate-factor", o.rate_factor, "replay speed, 1 = as recorded")
            ->check(CLI::Range(0.01, 100.0));
        app.add_option("--topics", o.replay_topics, "replay only these topics")->delimiter(',');
        app.add_option("--source", o.source,
                       "replay from recording.mcap or the CSVs (auto: MCAP when present)")
            ->check(CLI::IsMember({"auto", "mcap", "csv"}));
      });
}
