#pragma once

// `--mcap FILE` of `ddmr sim` and `ddmr run`: the run's MCAP recording (lib/recording),
// opened before the run starts and closed after it.

#include <memory>
#include <string>

#include "ddmr/recording/mcap_recorder.hpp"
#include "ddmr/scenario/scenario.hpp"

namespace ddmr::app {

/// The recorder of `path` for this scenario's robot (null for an empty path). `wall_clock`:
/// log times from CLOCK_REALTIME now (`ddmr run`), else the simulated time from 0 (`ddmr
/// sim`). Throws recording::RecordingError "cannot write PATH: why".
[[nodiscard]] std::unique_ptr<recording::McapRecorder> open_mcap(const std::string& path,
                                                                 const scenario::Scenario& scenario,
                                                                 bool wall_clock);

/// Ends the file (null: nothing). False when that or an earlier write failed: `who: error
/// writing PATH: why` on stderr.
[[nodiscard]] bool close_mcap(recording::McapRecorder* recorder, const char* who);

}  // namespace ddmr::app
