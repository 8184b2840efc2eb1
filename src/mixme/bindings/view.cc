// mixme.view (python/mixme/view.py): a run's archive explorer page, the same file as
// `mixme view` (mixme/view/page.h).

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "mixme/experiment/reevaluate.h"
#include "mixme/experiment/run_folder.h"
#include "mixme/view/page.h"

namespace py = pybind11;

namespace mixme::python {

void bind_view(py::module_& m) {
  m.def(
      "write_view",
      [](const std::string& run_dir, const std::string& out, const std::vector<CellIndex>& cells,
         std::size_t replays, std::uint64_t episode, int length) {
        ViewPage page;
        {
          py::gil_scoped_release release;
          const StoredRun run = load_run(run_dir);
          ViewOptions options;
          options.cells = cells;
          options.replays = replays;
          options.episode = episode;
          options.length = length;
          page = view_page(run, options);
          write_file_atomically(out, page.html);
        }
        py::dict info;
        info["bytes"] = page.html.size();
        info["replay_bytes"] = page.replay_bytes;
        info["library_bytes"] = page.library_bytes;
        info["replay_cells"] = page.replay_cells;
        return info;
      },
      py::arg("run_dir"), py::arg("out"), py::arg("cells"), py::arg("replays"), py::arg("episode"),
      py::arg("length"),
      "Writes the archive explorer of run_dir to out; returns its sizes and replayed cells.");
}

}  // namespace mixme::python
