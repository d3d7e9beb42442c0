#include "services/trial/trial_node.hpp"

int main(int argc, char** argv) {
  using namespace cohelm;
  trial::Options o;
  return runtime::service_main<trial::Config>(
      argc, argv, "trial", &trial::describe,
      [&](runtime::Context& ctx, const trial::Config& cfg) {
        if (o.command == "live") return trial::run_live(ctx, cfg, o);
        if (o.command == "experiment") return trial::run_experiment(ctx, cfg, o);
        ctx.log().error("say what to run: trial experiment | trial live (see --help)");
        return 2;
      },
      [&](CLI::App& app) {
        app.add_option("command", o.command, "experiment (lockstep batch study) or live (trials over DDS)")
            ->check(CLI::IsMember({"experiment", "live"}));
        app.add_option("--out", o.out, "run folder (default runs/<UTC stamp>)");
        app.add_option("--modes", o.modes, "live: trials to run in order, e.g. MC,CC")
            ->delimiter(',')
            ->check(CLI::IsMember({"MC", "CC"}));
        app.add_option("--participant", o.participant, "live: simulated participant (1-based)")
            ->check(CLI::Range(1, 1000));
        app.add_option("--participants", o.participants, "experiment: number of participants")
            ->check(CLI::Range(1, 1000));
        app.add_option("--seed", o.seed, "master seed");
        app.add_option("--scenario", o.scenario, "scenario name or file");
        app.add_option("--meta", o.meta, "KEY=VALUE stored in meta.json");
      });
}
