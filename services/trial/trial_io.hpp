// Writing a run folder: the layout tools/analyze.py reads.
//   RUN/trials.csv                   one row per trial (TRIALS_COLUMNS)
//   RUN/summary.json                 per trial: mode, rmse_e2_m, rmse_e3_rad, time_s, assist_active_fraction,
//   ... RUN/timeseries/p<P>_<MODE>.csv   20 Hz series of one trial RUN/scenario.json                the map:
//   pool, dense path polyline, gaps, tags, targets RUN/meta.json                    what was run: version,
//   seed, scenario, configs
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "services/trial/core/lockstep.hpp"

namespace cohelm::trial {

/// Extra per-trial fields from people (questionnaire answers), by column name.
using ExtraColumns = std::map<std::string, std::string>;

void write_series(const std::filesystem::path& file, const std::vector<SeriesRow>& rows);
nlohmann::ordered_json scenario_json(const scenario::Scenario& sc);
/// trials.csv and summary.json for all outcomes (extras optional, same order).
void write_trials(const std::filesystem::path& run, const std::vector<TrialOutcome>& outcomes,
                  const std::vector<ExtraColumns>& extras = {});
void write_json(const std::filesystem::path& file, const nlohmann::ordered_json& j);
std::string series_name(const ScheduledTrial& t);

}  // namespace cohelm::trial
