#include "mixme/view/page.h"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

#include "mixme/core/error.h"
#include "mixme/core/text_file.h"
#include "mixme/experiment/build_info.h"
#include "mixme/experiment/particle_options.h"

namespace mixme {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string read_text(const fs::path& p) { return read_own_file_or_empty(p.string()); }

std::string base64(const std::string& bytes) {
  static const char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string unbase64(const std::string& text) {
  std::string out;
  unsigned v = 0;
  int bits = 0;
  for (const char c : text) {
    int x;
    if (c >= 'A' && c <= 'Z')
      x = c - 'A';
    else if (c >= 'a' && c <= 'z')
      x = c - 'a' + 26;
    else if (c >= '0' && c <= '9')
      x = c - '0' + 52;
    else if (c == '+')
      x = 62;
    else if (c == '/')
      x = 63;
    else
      continue;
    v = (v << 6) | static_cast<unsigned>(x);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>((v >> bits) & 0xff);
    }
  }
  return out;
}

std::string deflate(const std::string& raw) {
  uLongf size = compressBound(raw.size());
  std::string out(size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(out.data()), &size,
                reinterpret_cast<const Bytef*>(raw.data()), raw.size(), 9) != Z_OK) {
    throw std::runtime_error("zlib compress2 failed");
  }
  out.resize(size);
  return out;
}

std::string inflate(const std::string& packed, std::size_t raw_size) {
  std::string out(raw_size, '\0');
  uLongf size = raw_size;
  if (uncompress(reinterpret_cast<Bytef*>(out.data()), &size,
                 reinterpret_cast<const Bytef*>(packed.data()), packed.size()) != Z_OK ||
      size != raw_size) {
    throw std::runtime_error("zlib uncompress failed");
  }
  return out;
}

// A finite double or JSON null.
json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json vector_json(const std::vector<double>& v) {
  json a = json::array();
  for (const double x : v) a.push_back(number_or_null(x));
  return a;
}

// The archive's float arrays in the page: 7 significant digits are enough to draw and show.
json float_array(const double* v, std::size_t n) {
  json a = json::array();
  for (std::size_t i = 0; i < n; ++i) {
    if (std::isfinite(v[i]))
      a.push_back(static_cast<float>(v[i]));
    else
      a.push_back(nullptr);
  }
  return a;
}

std::string replace_once(std::string text, const std::string& marker, std::string_view with) {
  const std::size_t at = text.find(marker);
  if (at == std::string::npos) throw std::logic_error("page template lacks " + marker);
  text.replace(at, marker.size(), with);
  return text;
}

// Text inside <script>: a "</script" in it would end the element early.
std::string script_safe(std::string_view text) {
  std::string out(text);
  std::size_t at = 0;
  while ((at = out.find("</", at)) != std::string::npos) {
    out.replace(at, 2, "<\\/");
    at += 3;
  }
  return out;
}

std::string html_escape(std::string_view text) {
  std::string out;
  for (const char c : text) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else
      out += c;
  }
  return out;
}

std::vector<CellIndex> replay_cells(const StoredRun& run, const ViewOptions& options) {
  const Checkpoint& ckpt = run.checkpoint;
  const CellIndex best = best_stored_elite(ckpt);
  if (best < 0) throw InputError("the archive of '" + run.dir + "' is empty");
  std::vector<CellIndex> cells = {best};
  std::set<CellIndex> seen = {best};
  for (const CellIndex c : options.cells) {
    if (c < 0 || static_cast<std::size_t>(c) >= ckpt.num_cells) {
      throw InputError("--cells: cell " + std::to_string(c) + " is outside the archive (0.." +
                       std::to_string(ckpt.num_cells - 1) + ")");
    }
    if (!ckpt.filled[c]) {
      throw InputError("--cells: cell " + std::to_string(c) + " of '" + run.dir +
                       "' holds no elite");
    }
    if (seen.insert(c).second) cells.push_back(c);
  }
  if (cells.size() < options.replays) {
    // The spread set (best elite first, then farthest-first; returned in cell order).
    for (const CellIndex c : spread_stored_elites(ckpt, options.replays)) {
      if (cells.size() >= options.replays) break;
      if (seen.insert(c).second) cells.push_back(c);
    }
  }
  return cells;
}

}  // namespace

EncodedFrames encode_frames(const Replay& replay) {
  EncodedFrames e;
  const int nb = replay.num_bodies - 1;  // without the world
  const int nf = replay.num_frames();
  const int channels = nb * 7;
  auto value = [&](int f, int b, int k) {  // body b >= 1
    return replay.frames[(static_cast<std::size_t>(f) * replay.num_bodies + b) * 7 + k];
  };
  for (int k = 0; k < 3; ++k) {
    e.lo[k] = INFINITY;
    e.hi[k] = -INFINITY;
  }
  for (int f = 0; f < nf; ++f) {
    for (int b = 1; b <= nb; ++b) {
      for (int k = 0; k < 3; ++k) {
        const double x = value(f, b, k);
        if (!std::isfinite(x)) continue;
        e.lo[k] = std::min(e.lo[k], x);
        e.hi[k] = std::max(e.hi[k], x);
      }
    }
  }
  for (int k = 0; k < 3; ++k) {
    if (!(e.lo[k] <= e.hi[k])) e.lo[k] = e.hi[k] = 0.0;
  }
  // Channel-major int16 codes, each channel delta-coded along time (mod 2^16).
  std::vector<std::uint16_t> codes(static_cast<std::size_t>(channels) * nf);
  for (int b = 1; b <= nb; ++b) {
    for (int k = 0; k < 7; ++k) {
      const int c = (b - 1) * 7 + k;
      std::int32_t previous = 0, last_code = 0;
      for (int f = 0; f < nf; ++f) {
        const double x = value(f, b, k);
        std::int32_t code = last_code;  // a non-finite value (diverged step) repeats the last
        if (std::isfinite(x)) {
          if (k < 3) {
            const double span = e.hi[k] - e.lo[k];
            code =
                span > 0
                    ? static_cast<std::int32_t>(std::lround((x - e.lo[k]) / span * 65534.0)) - 32767
                    : 0;
          } else {
            code = static_cast<std::int32_t>(std::lround(std::clamp(x, -1.0, 1.0) * 32767.0));
          }
        }
        last_code = code;
        codes[static_cast<std::size_t>(c) * nf + f] =
            static_cast<std::uint16_t>((code - previous) & 0xffff);
        previous = code;
      }
    }
  }
  std::string raw(codes.size() * 2, '\0');
  for (std::size_t i = 0; i < codes.size(); ++i) {
    raw[2 * i] = static_cast<char>(codes[i] & 0xff);
    raw[2 * i + 1] = static_cast<char>(codes[i] >> 8);
  }
  e.raw_bytes = raw.size();
  e.base64 = base64(deflate(raw));
  return e;
}

std::vector<double> decode_frames(const EncodedFrames& encoded, int num_bodies, int num_frames) {
  const int nb = num_bodies - 1;
  const std::string raw =
      inflate(unbase64(encoded.base64), static_cast<std::size_t>(nb) * 7 * num_frames * 2);
  std::vector<double> out(static_cast<std::size_t>(num_frames) * nb * 7);
  for (int c = 0; c < nb * 7; ++c) {
    std::int16_t code = 0;
    const int b = c / 7, k = c % 7;
    for (int f = 0; f < num_frames; ++f) {
      const std::size_t i = static_cast<std::size_t>(c) * num_frames + f;
      const auto delta =
          static_cast<std::uint16_t>(static_cast<unsigned char>(raw[2 * i]) |
                                     (static_cast<unsigned char>(raw[2 * i + 1]) << 8));
      code = static_cast<std::int16_t>(static_cast<std::uint16_t>(code) + delta);
      double x;
      if (k < 3) {
        const double span = encoded.hi[k] - encoded.lo[k];
        x = encoded.lo[k] + (code + 32767) / 65534.0 * span;
      } else {
        x = code / 32767.0;
      }
      out[(static_cast<std::size_t>(f) * nb + b) * 7 + k] = x;
    }
  }
  return out;
}

nlohmann::json view_run_data(const StoredRun& run, const ViewOptions& options, ViewPage* page) {
  const Checkpoint& ckpt = run.checkpoint;
  const ExperimentConfig& cfg = run.config;
  page->replay_cells = replay_cells(run, options);
  const Replays recorded = record_replays(run, page->replay_cells, options.episode, options.length);

  json data;
  const std::size_t dim = ckpt.descriptor_dim;
  data["run"] = {
      {"dir", fs::absolute(run.dir).lexically_normal().string()},
      {"run_id", ckpt.run_id},
      {"env", cfg.env},
      {"method", cfg.method},
      {"partition", cfg.partition},
      {"seed", ckpt.seed},
      {"iteration", ckpt.iteration},
      {"evaluations", ckpt.counters.evaluations},
      {"episode_length", cfg.episode_length},
      {"qd_offset", ckpt.qd_offset},
      {"descriptor", is_particle_config(cfg) ? cfg.particles_descriptor : cfg.descriptor},
      {"mixme_commit", build_commit()}};
  std::vector<double> low = cfg.archive_low, high = cfg.archive_high;
  if (low.size() == 1) low.assign(dim, low[0]);
  if (high.size() == 1) high.assign(dim, high[0]);
  if (low.size() != dim || high.size() != dim) {  // centroids' range
    low.assign(dim, INFINITY);
    high.assign(dim, -INFINITY);
    for (std::size_t c = 0; c < ckpt.num_cells; ++c) {
      for (std::size_t k = 0; k < dim; ++k) {
        low[k] = std::min(low[k], ckpt.centroids[c * dim + k]);
        high[k] = std::max(high[k], ckpt.centroids[c * dim + k]);
      }
    }
  }
  json archive = {{"type", ckpt.archive_type},
                  {"cells", ckpt.num_cells},
                  {"dim", dim},
                  {"low", low},
                  {"high", high},
                  {"grid_shape", cfg.archive_grid_shape},
                  {"centroids", float_array(ckpt.centroids.data(), ckpt.centroids.size())},
                  {"descriptors", float_array(ckpt.descriptors.data(), ckpt.descriptors.size())}};
  json fitness = json::array();
  for (std::size_t c = 0; c < ckpt.num_cells; ++c) {
    fitness.push_back(ckpt.filled[c] ? number_or_null(ckpt.fitness[c]) : json(nullptr));
  }
  archive["fitness"] = std::move(fitness);
  data["archive"] = std::move(archive);

  // Axis names: "descriptor i", as `mixme plot` labels them, with the entry's name.
  json axes = json::array();
  const std::vector<std::string>& names = recorded.model.descriptor_names;
  for (std::size_t k = 0; k < dim; ++k) {
    axes.push_back("descriptor " + std::to_string(k) +
                   (k < names.size() ? " (" + names[k] + ")" : std::string()));
  }
  data["axes"] = std::move(axes);

  const fs::path dir(run.dir);
  data["metrics_csv"] = read_text(dir / "metrics.csv");
  json generalise = json::object();
  if (fs::is_directory(dir)) {
    std::vector<fs::path> csvs;
    for (const auto& entry : fs::directory_iterator(dir)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind("generalise_", 0) == 0 && entry.path().extension() == ".csv") {
        csvs.push_back(entry.path());
      }
    }
    std::sort(csvs.begin(), csvs.end());
    for (const auto& p : csvs) generalise[p.stem().string().substr(11)] = read_text(p);
  }
  data["generalise_csv"] = std::move(generalise);
  if (fs::exists(dir / "corrected.json")) {
    try {
      data["corrected"] = json::parse(read_text(dir / "corrected.json"));
    } catch (const json::exception&) {
      data["corrected"] = nullptr;  // unreadable: the page shows none
    }
  }

  const ReplayModel& model = recorded.model;
  json geoms = json::array();
  for (const ReplayGeom& g : model.geoms) {
    geoms.push_back({{"type", g.type},
                     {"body", g.body},
                     {"size", {g.size[0], g.size[1], g.size[2]}},
                     {"pos", {g.pos[0], g.pos[1], g.pos[2]}},
                     {"quat", {g.quat[0], g.quat[1], g.quat[2], g.quat[3]}},
                     {"rgba", {g.rgba[0], g.rgba[1], g.rgba[2], g.rgba[3]}}});
  }
  json agent_colours = json::array();
  for (std::size_t a = 0; a < model.agent_names.size(); ++a) {
    float rgb[3];
    agent_colour(static_cast<int>(a), rgb);
    agent_colours.push_back({rgb[0], rgb[1], rgb[2]});
  }
  data["model"] = {{"robot", model.robot},
                   {"dt", model.dt},
                   {"bodies", model.body_names},
                   {"body_agent", model.body_agent},
                   {"agents", model.agent_names},
                   {"agent_colours", agent_colours},
                   {"geoms", geoms}};
  json replays = json::array();
  for (const Replay& r : recorded.replays) {
    const EncodedFrames e = encode_frames(r);
    page->replay_bytes += e.base64.size();
    replays.push_back({{"cell", r.cell},
                       {"episode", r.episode},
                       {"seed", r.seed},
                       {"archived_fitness", number_or_null(r.archived_fitness)},
                       {"archived_descriptor", vector_json(r.archived_descriptor)},
                       {"return", number_or_null(r.total_reward)},
                       {"length", r.steps},
                       {"terminated", r.terminated},
                       {"diverged", r.diverged},
                       {"descriptor", vector_json(r.descriptor)},
                       {"frames", r.num_frames()},
                       {"lo", {e.lo[0], e.lo[1], e.lo[2]}},
                       {"hi", {e.hi[0], e.hi[1], e.hi[2]}},
                       {"data", e.base64}});
  }
  data["replays"] = std::move(replays);
  return data;
}

ViewPage view_page(const StoredRun& run, const ViewOptions& options) {
  ViewPage page;
  const nlohmann::json data = view_run_data(run, options, &page);
  page.html = view_html(data, &page.library_bytes);
  return page;
}

std::string view_html(const nlohmann::json& data, std::size_t* library_bytes) {
  const std::string_view three = view_asset("three.min.js");
  const std::string_view orbit = view_asset("OrbitControls.js");
  const std::string licence = html_escape(view_asset("three-copyright"));
  if (library_bytes) *library_bytes = three.size() + orbit.size() + licence.size();
  std::string html(view_asset("page.html"));
  html = replace_once(html, "/*MIXME_CSS*/", view_asset("explorer.css"));
  html = replace_once(html, "<!--MIXME_THREE_LICENSE-->", licence);
  html = replace_once(html, "/*MIXME_THREE*/", script_safe(three));
  html = replace_once(html, "/*MIXME_ORBIT*/", script_safe(orbit));
  // invalid UTF-8 (a path or CSV with other bytes) becomes U+FFFD rather than an exception
  html = replace_once(
      html, "/*MIXME_DATA*/",
      script_safe(data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)));
  html = replace_once(html, "/*MIXME_EXPLORER*/", script_safe(view_asset("explorer.js")));
  return html;
}

}  // namespace mixme
