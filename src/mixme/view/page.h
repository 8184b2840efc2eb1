#pragma once
// The archive explorer (mixme view): one self-contained HTML file per run folder, opened from
// disk with nothing fetched. It inlines three.js r111 (Debian libjs-three) with its licence, the
// explorer's own script, and the run's data as JSON: the archive (centroids, fitness,
// descriptors), metrics.csv, any generalise_*.csv and corrected.json, the robot's geoms and
// the replays (record_replays), each replay's frames quantised to int16, delta-coded per
// channel along time, deflated (zlib) and base64-encoded.

#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "mixme/core/types.h"
#include "mixme/experiment/reevaluate.h"
#include "mixme/view/replay.h"

namespace mixme {

struct ViewOptions {
  // Replays: the best elite always, then these cells, then elites spread over the descriptor
  // space (spread_stored_elites) until `replays` replays in all (a cell appears once).
  std::vector<CellIndex> cells;
  std::size_t replays = 16;
  std::uint64_t episode = 0;  // the initial state's episode index (as mixme eval's episode 0)
  int length = 0;             // control steps per replay at most; 0 = the run's episode_length
};

struct ViewPage {
  std::string html;
  std::size_t replay_bytes = 0;   // the replays' encoded frames (base64) in the page
  std::size_t library_bytes = 0;  // three.js, OrbitControls and the licence
  std::vector<CellIndex> replay_cells;
};

// The page of a run (load_run(dir)). Throws InputError as load_run and record_replays do, and
// for a cell outside the archive or without an elite.
ViewPage view_page(const StoredRun& run, const ViewOptions& options);

// The two halves of view_page: a run's data object (replays recorded; page->replay_cells and
// replay_bytes set), and the page around a data object (a run's, or a study's: see
// study_view_page), adding three.js' size to *library_bytes if given.
nlohmann::json view_run_data(const StoredRun& run, const ViewOptions& options, ViewPage* page);
std::string view_html(const nlohmann::json& data, std::size_t* library_bytes);

// `mixme study view`: one page for a study plan, one tab per robot with its methods side by
// side: their archive maps at one colour scale (per robot), their replays (the best elite
// first) and their learning and generalisation curves overlaid. Each (robot, method[-variant])
// shows one seed: `seed` if given, else the plan's first seed whose run folder
// (runs_dir/<unit id>) holds a checkpoint; without a run folder, its recorded results
// (results_dir/<unit id>: metrics.csv, generalise_*.csv, summary.json) give the curves only.
struct StudyViewOptions {
  std::string results_dir;  // default results/<plan name>
  std::string runs_dir;     // default runs/<plan name>
  std::uint64_t seed = 0;   // 0: the first seed with a run folder
  ViewOptions replays;      // per shown run (replays.replays replays each)
};
struct StudyViewPage {
  std::string html;
  std::size_t runs = 0;          // shown with archive and replays
  std::size_t results_only = 0;  // shown from results/ alone
  std::size_t missing = 0;       // neither a run folder nor recorded results
  std::size_t replay_bytes = 0;
};
StudyViewPage study_view_page(const std::string& plan_path, const StudyViewOptions& options);

// The frames of a replay as the page stores them (see the file comment): base64 text, and the
// per-axis position bounds (lo, hi) the int16 codes map to. Bodies 1 .. nbody-1 (not the world).
struct EncodedFrames {
  std::string base64;
  double lo[3] = {0, 0, 0};
  double hi[3] = {0, 0, 0};
  std::size_t raw_bytes = 0;
};
EncodedFrames encode_frames(const Replay& replay);
// The values the page decodes from an encoding (the same quantised frames, as doubles, in
// Replay::frames' layout for bodies 1 .. nbody-1): for tests of the round trip.
std::vector<double> decode_frames(const EncodedFrames& encoded, int num_bodies, int num_frames);

// An embedded page asset by name (page.html, explorer.js, explorer.css, three.min.js,
// OrbitControls.js, three-copyright); empty if unknown. Defined in the generated
// view_assets.cc (cmake/EmbedViewAssets.cmake).
std::string_view view_asset(const std::string& name);

}  // namespace mixme
