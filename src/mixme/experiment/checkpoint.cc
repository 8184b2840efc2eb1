#include "mixme/experiment/checkpoint.h"

#include <H5Cpp.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>

#include "mixme/core/error.h"
#include "mixme/core/text_file.h"
#include "mixme/experiment/run_folder.h"

namespace mixme {
namespace {

namespace fs = std::filesystem;
constexpr const char* kFormat = "mixme-checkpoint";
constexpr hsize_t kChunkBytes = 1 << 20;  // checksummed unit: at most ~1 MiB per chunk

// Version 3: the first 512 bytes are an HDF5 user block (HDF5 skips it) holding
// "mixme-checkpoint-digest v1\n" and "<size> <FNV-1a 64 in hex>\n" of every byte after it.
// A reader checks them on the bytes it has read and then opens those same bytes with HDF5,
// so a damaged file never reaches the HDF5 parser (which can loop or crash on some damage).
constexpr std::size_t kUserBlock = 512;
constexpr const char* kDigestMagic = "mixme-checkpoint-digest v1\n";
constexpr const char kHdf5Signature[] = "\x89HDF\r\n\x1a\n";

std::uint64_t fnv1a64(const char* data, std::size_t size) {
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t i = 0; i < size; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 1099511628211ull;
  }
  return h;
}

// Fills the digest header (version 3) into the first kUserBlock bytes of bytes, which hold
// an HDF5 image after them. HDF5 looks for its superblock at offsets 0, 512, 1024, ... and
// takes addresses relative to where it finds it, so the result is an HDF5 file with a 512-byte
// user block.
void seal_image(std::string* bytes) {
  char header[kUserBlock] = {};
  const std::size_t body = bytes->size() - kUserBlock;
  std::snprintf(header, sizeof(header), "%s%zu %016llx\n", kDigestMagic, body,
                static_cast<unsigned long long>(fnv1a64(bytes->data() + kUserBlock, body)));
  std::memcpy(bytes->data(), header, kUserBlock);
}

// Which reader a file's first bytes call for.
enum class Envelope { kSealed, kPlainHdf5, kOther };
Envelope envelope_of(const std::string& bytes) {
  const std::size_t magic = std::strlen(kDigestMagic);
  if (bytes.compare(0, magic, kDigestMagic) == 0) return Envelope::kSealed;
  if (bytes.compare(0, sizeof(kHdf5Signature) - 1, kHdf5Signature) == 0) {
    return Envelope::kPlainHdf5;
  }
  return Envelope::kOther;
}

// Throws InputError unless the user block's size and digest match the bytes after it. Reads
// the file in pieces (a checkpoint can be many GiB: no copy of it is held in memory).
void check_seal(std::istream& in, std::uint64_t file_size, const std::string& path) {
  const std::string restore = "; restore the run folder from a backup";
  unsigned long long size = 0, digest = 0;
  std::string header(kUserBlock, '\0');
  in.seekg(0);
  in.read(header.data(), static_cast<std::streamsize>(kUserBlock));
  header.resize(static_cast<std::size_t>(std::max<std::streamsize>(0, in.gcount())));
  if (file_size < kUserBlock ||
      std::sscanf(header.c_str() + std::strlen(kDigestMagic), "%llu %llx", &size, &digest) != 2) {
    throw InputError("checkpoint '" + path + "' is corrupt: its digest header is damaged" +
                     restore);
  }
  const std::uint64_t body = file_size - kUserBlock;
  if (size != body) {
    throw InputError("checkpoint '" + path + "' is corrupt: " + std::to_string(body) +
                     " bytes after its header, the header says " + std::to_string(size) +
                     " (truncated or extended)" + restore);
  }
  std::uint64_t h = 1469598103934665603ull;
  std::vector<char> piece(std::size_t{1} << 20);
  std::uint64_t done = 0;
  while (done < body) {
    const std::size_t want =
        static_cast<std::size_t>(std::min<std::uint64_t>(piece.size(), body - done));
    in.read(piece.data(), static_cast<std::streamsize>(want));
    if (static_cast<std::size_t>(in.gcount()) != want) {
      throw InputError("checkpoint '" + path + "' cannot be read (it shrank while being read)");
    }
    for (std::size_t i = 0; i < want; ++i) {
      h ^= static_cast<unsigned char>(piece[i]);
      h *= 1099511628211ull;
    }
    done += want;
  }
  if (digest != h) {
    throw InputError("checkpoint '" + path +
                     "' is corrupt: its bytes do not match the digest written with them" + restore);
  }
}

H5::StrType string_type() { return H5::StrType(H5::PredType::C_S1, H5T_VARIABLE); }

void write_string_attr(H5::H5Object& obj, const char* name, const std::string& value) {
  H5::Attribute attr = obj.createAttribute(name, string_type(), H5::DataSpace(H5S_SCALAR));
  attr.write(string_type(), value);
}

template <typename T>
void write_scalar_attr(H5::H5Object& obj, const char* name, const H5::PredType& type, T value) {
  H5::Attribute attr = obj.createAttribute(name, type, H5::DataSpace(H5S_SCALAR));
  attr.write(type, &value);
}

// Non-empty datasets are chunked (whole rows, ~1 MiB a chunk) with the Fletcher32 checksum
// filter: HDF5 verifies every chunk it reads and fails the read of a corrupt one.
template <typename T>
void write_dataset(H5::Group& parent, const std::string& name, const H5::PredType& type,
                   const std::vector<T>& data, std::vector<hsize_t> dims) {
  H5::DataSpace space(static_cast<int>(dims.size()), dims.data());
  H5::DSetCreatPropList props;
  if (!data.empty()) {
    std::vector<hsize_t> chunk = dims;
    hsize_t row_bytes = sizeof(T);
    for (std::size_t d = 1; d < dims.size(); ++d) row_bytes *= dims[d];
    chunk[0] = std::max<hsize_t>(1, std::min<hsize_t>(dims[0], kChunkBytes / row_bytes));
    props.setChunk(static_cast<int>(chunk.size()), chunk.data());
    props.setFletcher32();
  }
  H5::DataSet ds = parent.createDataSet(name, type, space, props);
  if (!data.empty()) ds.write(data.data(), type);
}

std::string read_string_attr(const H5::H5Object& obj, const char* name) {
  H5::Attribute attr = obj.openAttribute(name);
  std::string value;
  attr.read(attr.getStrType(), value);
  return value;
}

template <typename T>
T read_scalar_attr(const H5::H5Object& obj, const char* name, const H5::PredType& type) {
  H5::Attribute attr = obj.openAttribute(name);
  if (attr.getSpace().getSimpleExtentNpoints() != 1) {
    throw InputError(std::string("attribute /") + name + " is not a scalar");
  }
  T value{};
  attr.read(type, &value);
  return value;
}

// Reads a dataset; with checked (version 2) a non-empty one must carry the Fletcher32 filter
// and pass it, else InputError names the dataset.
template <typename T>
std::vector<T> read_dataset(const H5::Group& parent, const std::string& name,
                            const H5::PredType& type, std::vector<hsize_t>* dims_out,
                            const std::string& path, bool checked) {
  H5::DataSet ds = parent.openDataSet(name);
  H5::DataSpace space = ds.getSpace();
  const int rank = space.getSimpleExtentNdims();
  std::vector<hsize_t> dims(rank);
  space.getSimpleExtentDims(dims.data());
  std::vector<T> data(space.getSimpleExtentNpoints());
  if (!data.empty()) {
    if (checked) {
      const H5::DSetCreatPropList props = ds.getCreatePlist();
      unsigned flags = 0;
      size_t nelmts = 0;
      unsigned filter_config = 0;
      if (H5Pget_filter_by_id2(props.getId(), H5Z_FILTER_FLETCHER32, &flags, &nelmts, nullptr, 0,
                               nullptr, &filter_config) < 0) {
        throw InputError("checkpoint '" + path + "': dataset " + name +
                         " has no checksum (a version 2 checkpoint checksums every dataset)");
      }
    }
    try {
      ds.read(data.data(), type);
    } catch (const H5::Exception& e) {
      throw InputError("checkpoint '" + path + "' is corrupt: dataset " + name +
                       " fails its checksum or cannot be read (" + e.getDetailMsg() +
                       "); restore the run folder from a backup");
    }
  }
  if (dims_out) *dims_out = dims;
  return data;
}

// FNV-1a 64 of the attributes that describe the run, in a fixed order: version 2 stores it
// as /attributes_digest so a flipped byte in any of them is detected.
std::uint64_t attributes_digest(const Checkpoint& c) {
  std::string text;
  auto add = [&text](const std::string& key, const std::string& value) {
    text += key + "=" + std::to_string(value.size()) + ":" + value + "\n";
  };
  add("run_id", c.run_id);
  add("config", c.config_yaml);
  add("iteration", std::to_string(c.iteration));
  add("seed", std::to_string(c.seed));
  add("evaluations", std::to_string(c.counters.evaluations));
  add("env_steps", std::to_string(c.counters.env_steps));
  std::uint64_t bits = 0;
  std::memcpy(&bits, &c.wall_time, sizeof(bits));
  add("wall_time", std::to_string(bits));
  std::memcpy(&bits, &c.qd_offset, sizeof(bits));
  add("qd_offset", std::to_string(bits));
  add("archive_type", c.archive_type);
  std::string sizes;
  for (auto s : c.agent_sizes) sizes += std::to_string(s) + ",";
  add("agent_sizes", sizes);
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char ch : text) {
    h ^= ch;
    h *= 1099511628211ull;
  }
  return h;
}

void check(bool ok, const std::string& path, const std::string& what) {
  if (!ok) throw InputError("checkpoint '" + path + "' is inconsistent: " + what);
}

}  // namespace

void capture_archive(const Archive& archive, Checkpoint* ckpt) {
  const std::size_t cells = archive.num_cells();
  const std::size_t dim = archive.descriptor_dim();
  const TeamLayout& layout = archive.layout();
  ckpt->archive_type = archive.tessellation().type();
  ckpt->num_cells = cells;
  ckpt->descriptor_dim = dim;
  ckpt->centroids = archive.tessellation().centroids();
  ckpt->filled.assign(cells, 0);
  ckpt->fitness.assign(cells, std::numeric_limits<double>::quiet_NaN());
  ckpt->descriptors.assign(cells * dim, std::numeric_limits<double>::quiet_NaN());
  ckpt->agent_sizes = layout.agent_sizes();
  ckpt->agents.assign(layout.num_agents(), {});
  for (std::size_t i = 0; i < layout.num_agents(); ++i) {
    ckpt->agents[i].assign(cells * layout.agent_size(i), Gene{0});
  }
  ckpt->fill_order.assign(archive.filled_cells().begin(), archive.filled_cells().end());
  for (CellIndex c : archive.filled_cells()) {
    ckpt->filled[c] = 1;
    ckpt->fitness[c] = archive.fitness(c);
    const double* d = archive.descriptor(c);
    std::copy(d, d + dim, ckpt->descriptors.begin() + c * dim);
    const Gene* team = archive.team(c);
    for (std::size_t i = 0; i < layout.num_agents(); ++i) {
      const Gene* agent = team + layout.agent_offset(i);
      std::copy(agent, agent + layout.agent_size(i),
                ckpt->agents[i].begin() + c * layout.agent_size(i));
    }
  }
}

void restore_archive(const Checkpoint& ckpt, Archive* archive) {
  const TeamLayout& layout = archive->layout();
  if (ckpt.num_cells != archive->num_cells() || ckpt.descriptor_dim != archive->descriptor_dim()) {
    throw InputError("checkpoint archive has " + std::to_string(ckpt.num_cells) + " cells of " +
                     std::to_string(ckpt.descriptor_dim) +
                     "-D descriptors; the run's archive has " +
                     std::to_string(archive->num_cells()) + " of " +
                     std::to_string(archive->descriptor_dim()) + "-D");
  }
  if (ckpt.archive_type != archive->tessellation().type()) {
    throw InputError("checkpoint archive is '" + ckpt.archive_type + "', the run's is '" +
                     archive->tessellation().type() + "'");
  }
  if (ckpt.agent_sizes != layout.agent_sizes()) {
    throw InputError("checkpoint team layout differs from the run's (agent sizes)");
  }
  if (ckpt.centroids != archive->tessellation().centroids()) {
    throw InputError("checkpoint centroids differ from the run's tessellation");
  }
  archive->clear();
  std::vector<Gene> genes(layout.total());
  for (std::int64_t c : ckpt.fill_order) {
    for (std::size_t i = 0; i < layout.num_agents(); ++i) {
      const std::size_t size = layout.agent_size(i);
      std::copy(ckpt.agents[i].begin() + c * size, ckpt.agents[i].begin() + (c + 1) * size,
                genes.begin() + layout.agent_offset(i));
    }
    archive->set_cell(c, ckpt.fitness[c], ckpt.descriptors.data() + c * ckpt.descriptor_dim,
                      genes.data());
  }
}

namespace {

// The sealed image of ckpt. If release is ckpt itself, each agent's genes are freed as soon
// as HDF5 holds them, so the image does not sit beside a second full copy of the archive.
std::string encode_image(const Checkpoint& ckpt, Checkpoint* release) {
  static std::atomic<unsigned> image_counter{0};
  const hsize_t cells = ckpt.num_cells;
  const hsize_t dim = ckpt.descriptor_dim;
  try {
    H5::Exception::dontPrint();
    // The core driver without a backing store keeps the whole file in memory. (The 1.8
    // superblock v2 would checksum the metadata too, but HDF5 1.10.8's H5Fget_file_image
    // returns it with a stale checksum: the default, oldest format is used.)
    H5::FileAccPropList access;
    std::size_t estimate = (1 << 16) + ckpt.config_yaml.size() + ckpt.metrics_rows.size() +
                           8 * (ckpt.centroids.size() + ckpt.fitness.size() +
                                ckpt.descriptors.size() + ckpt.fill_order.size()) +
                           ckpt.filled.size();
    for (const auto& agent : ckpt.agents) estimate += sizeof(Gene) * agent.size();
    estimate += ckpt.gradient_state.size();
    access.setCore(estimate + estimate / 8, false);  // one allocation for the whole file
    H5::H5File file("mixme-checkpoint-image-" + std::to_string(image_counter++), H5F_ACC_TRUNC,
                    H5::FileCreatPropList::DEFAULT, access);
    {
      H5::Group root = file.openGroup("/");
      write_string_attr(root, "format", kFormat);
      write_scalar_attr(root, "version", H5::PredType::NATIVE_INT, kCheckpointVersion);
      write_string_attr(root, "run_id", ckpt.run_id);
      write_string_attr(root, "config", ckpt.config_yaml);
      write_scalar_attr(root, "iteration", H5::PredType::NATIVE_UINT64, ckpt.iteration);
      write_scalar_attr(root, "seed", H5::PredType::NATIVE_UINT64, ckpt.seed);
      write_scalar_attr(root, "evaluations", H5::PredType::NATIVE_UINT64,
                        ckpt.counters.evaluations);
      write_scalar_attr(root, "env_steps", H5::PredType::NATIVE_UINT64, ckpt.counters.env_steps);
      write_scalar_attr(root, "wall_time", H5::PredType::NATIVE_DOUBLE, ckpt.wall_time);
      write_scalar_attr(root, "qd_offset", H5::PredType::NATIVE_DOUBLE, ckpt.qd_offset);
      write_string_attr(root, "archive_type", ckpt.archive_type);

      write_dataset(root, "centroids", H5::PredType::NATIVE_DOUBLE, ckpt.centroids, {cells, dim});
      write_dataset(root, "filled", H5::PredType::NATIVE_UINT8, ckpt.filled, {cells});
      write_dataset(root, "fitness", H5::PredType::NATIVE_DOUBLE, ckpt.fitness, {cells});
      write_dataset(root, "descriptors", H5::PredType::NATIVE_DOUBLE, ckpt.descriptors,
                    {cells, dim});
      write_dataset(root, "fill_order", H5::PredType::NATIVE_INT64, ckpt.fill_order,
                    {static_cast<hsize_t>(ckpt.fill_order.size())});
      const std::vector<std::uint8_t> metrics(ckpt.metrics_rows.begin(), ckpt.metrics_rows.end());
      write_dataset(root, "metrics_csv", H5::PredType::NATIVE_UINT8, metrics,
                    {static_cast<hsize_t>(metrics.size())});

      std::vector<std::uint64_t> sizes(ckpt.agent_sizes.begin(), ckpt.agent_sizes.end());
      const hsize_t num_agents = sizes.size();
      H5::Attribute sizes_attr = root.createAttribute("agent_sizes", H5::PredType::NATIVE_UINT64,
                                                      H5::DataSpace(1, &num_agents));
      sizes_attr.write(H5::PredType::NATIVE_UINT64, sizes.data());
      write_scalar_attr(root, "attributes_digest", H5::PredType::NATIVE_UINT64,
                        attributes_digest(ckpt));
      H5::Group agents = file.createGroup("agents");
      for (std::size_t i = 0; i < ckpt.agents.size(); ++i) {
        write_dataset(agents, std::to_string(i), H5::PredType::NATIVE_FLOAT, ckpt.agents[i],
                      {cells, static_cast<hsize_t>(ckpt.agent_sizes[i])});
        if (release != nullptr) std::vector<Gene>().swap(release->agents[i]);
      }
      if (!ckpt.gradient_state.empty()) {
        const std::vector<std::uint8_t> state(ckpt.gradient_state.begin(),
                                              ckpt.gradient_state.end());
        if (release != nullptr) std::string().swap(release->gradient_state);
        write_dataset(root, "gradient_state", H5::PredType::NATIVE_UINT8, state,
                      {static_cast<hsize_t>(state.size())});
      }
    }
    file.flush(H5F_SCOPE_GLOBAL);
    const ssize_t size = H5Fget_file_image(file.getId(), nullptr, 0);
    if (size < 0) throw std::runtime_error("HDF5 could not size the checkpoint image");
    // The image goes straight behind the room for the digest header (no second copy).
    std::string bytes(kUserBlock + static_cast<std::size_t>(size), '\0');
    if (H5Fget_file_image(file.getId(), bytes.data() + kUserBlock,
                          static_cast<std::size_t>(size)) != size) {
      throw std::runtime_error("HDF5 could not copy the checkpoint image");
    }
    file.close();
    seal_image(&bytes);
    return bytes;
  } catch (const H5::Exception& e) {
    throw std::runtime_error("building the checkpoint failed: " + e.getDetailMsg());
  }
}

}  // namespace

std::string encode_checkpoint(const Checkpoint& ckpt) { return encode_image(ckpt, nullptr); }

void write_checkpoint(const std::string& path, const Checkpoint& ckpt) {
  write_file_atomically(path, encode_image(ckpt, nullptr));
}

void write_checkpoint(const std::string& path, Checkpoint&& ckpt) {
  write_file_atomically(path, encode_image(ckpt, &ckpt));
}

namespace {

// Seconds a child may take to read an unsealed checkpoint (a legacy archive of a million
// cells reads in well under one); $MIXME_CHECKPOINT_PROBE_SECONDS overrides (tests).
unsigned probe_seconds() {
  const char* env = std::getenv("MIXME_CHECKPOINT_PROBE_SECONDS");
  const long v = env ? std::strtol(env, nullptr, 10) : 0;
  return v > 0 && v < 3600 ? static_cast<unsigned>(v) : 30u;
}

// The HDF5 part of read_checkpoint: the file at path, whose envelope was checked.
Checkpoint parse_hdf5_checkpoint(const std::string& path, Envelope envelope) {
  H5::Exception::dontPrint();
  Checkpoint ckpt;
  try {
    // HDF5 opens the file that was just checked. (Checkpoints are only ever replaced whole, by
    // an atomic rename of a complete file, so what it opens is what was checked or a newer,
    // complete checkpoint.)
    H5::H5File file(path, H5F_ACC_RDONLY);
    H5::Group root = file.openGroup("/");
    if (!root.attrExists("format") || read_string_attr(root, "format") != kFormat) {
      throw InputError("'" + path + "' is an HDF5 file but not a Mix-ME checkpoint (no /format = " +
                       kFormat + ")");
    }
    const int version = read_scalar_attr<int>(root, "version", H5::PredType::NATIVE_INT);
    if (version < 1 || version > kCheckpointVersion) {
      throw InputError("checkpoint '" + path + "' has version " + std::to_string(version) +
                       "; this build reads versions 1 to " + std::to_string(kCheckpointVersion));
    }
    if (version >= 3 && envelope != Envelope::kSealed) {
      throw InputError("checkpoint '" + path + "' is corrupt: a version " +
                       std::to_string(version) +
                       " checkpoint without its digest header; restore the run folder from a "
                       "backup");
    }
    const bool checked = version >= 2;
    ckpt.version = version;
    if (checked) ckpt.run_id = read_string_attr(root, "run_id");
    ckpt.config_yaml = read_string_attr(root, "config");
    ckpt.iteration =
        read_scalar_attr<std::uint64_t>(root, "iteration", H5::PredType::NATIVE_UINT64);
    ckpt.seed = read_scalar_attr<std::uint64_t>(root, "seed", H5::PredType::NATIVE_UINT64);
    ckpt.counters.evaluations =
        read_scalar_attr<std::uint64_t>(root, "evaluations", H5::PredType::NATIVE_UINT64);
    ckpt.counters.env_steps =
        read_scalar_attr<std::uint64_t>(root, "env_steps", H5::PredType::NATIVE_UINT64);
    ckpt.wall_time = read_scalar_attr<double>(root, "wall_time", H5::PredType::NATIVE_DOUBLE);
    ckpt.qd_offset = read_scalar_attr<double>(root, "qd_offset", H5::PredType::NATIVE_DOUBLE);
    ckpt.archive_type = read_string_attr(root, "archive_type");
    H5::Attribute sizes_attr = root.openAttribute("agent_sizes");
    std::vector<std::uint64_t> sizes(sizes_attr.getSpace().getSimpleExtentNpoints());
    if (!sizes.empty()) sizes_attr.read(H5::PredType::NATIVE_UINT64, sizes.data());
    ckpt.agent_sizes.assign(sizes.begin(), sizes.end());
    if (checked) {
      const auto stored =
          read_scalar_attr<std::uint64_t>(root, "attributes_digest", H5::PredType::NATIVE_UINT64);
      if (stored != attributes_digest(ckpt)) {
        throw InputError("checkpoint '" + path +
                         "' is corrupt: its attributes (config, counters, run id) do not match "
                         "/attributes_digest; restore the run folder from a backup");
      }
    }

    auto read = [&](const H5::Group& group, const std::string& name, const H5::PredType& type,
                    std::vector<hsize_t>* dims, auto tag) {
      using T = decltype(tag);
      return read_dataset<T>(group, name, type, dims, path, checked);
    };
    std::vector<hsize_t> dims;
    ckpt.centroids = read(root, "/centroids", H5::PredType::NATIVE_DOUBLE, &dims, double{});
    check(dims.size() == 2, path, "/centroids is not 2-D");
    ckpt.num_cells = dims[0];
    ckpt.descriptor_dim = dims[1];
    const std::size_t cells = ckpt.num_cells;
    const std::size_t dim = ckpt.descriptor_dim;
    ckpt.filled = read(root, "/filled", H5::PredType::NATIVE_UINT8, &dims, std::uint8_t{});
    check(ckpt.filled.size() == cells, path, "/filled size");
    ckpt.fitness = read(root, "/fitness", H5::PredType::NATIVE_DOUBLE, &dims, double{});
    check(ckpt.fitness.size() == cells, path, "/fitness size");
    ckpt.descriptors = read(root, "/descriptors", H5::PredType::NATIVE_DOUBLE, &dims, double{});
    check(ckpt.descriptors.size() == cells * dim, path, "/descriptors size");
    ckpt.fill_order = read(root, "/fill_order", H5::PredType::NATIVE_INT64, &dims, std::int64_t{});
    std::size_t num_filled = 0;
    for (auto f : ckpt.filled) num_filled += f != 0;
    check(ckpt.fill_order.size() == num_filled, path, "/fill_order does not match /filled");
    for (auto c : ckpt.fill_order) {
      check(c >= 0 && static_cast<std::size_t>(c) < cells && ckpt.filled[c], path,
            "/fill_order names a cell that is not filled");
    }
    if (checked) {
      const auto metrics =
          read(root, "/metrics_csv", H5::PredType::NATIVE_UINT8, &dims, std::uint8_t{});
      ckpt.metrics_rows.assign(metrics.begin(), metrics.end());
    }
    if (root.nameExists("gradient_state")) {
      const auto state =
          read(root, "/gradient_state", H5::PredType::NATIVE_UINT8, &dims, std::uint8_t{});
      ckpt.gradient_state.assign(state.begin(), state.end());
    }

    H5::Group agents = file.openGroup("agents");
    for (std::size_t i = 0; i < sizes.size(); ++i) {
      ckpt.agents.push_back(
          read(agents, "/agents/" + std::to_string(i), H5::PredType::NATIVE_FLOAT, &dims, Gene{}));
      check(ckpt.agents.back().size() == cells * sizes[i], path,
            "/agents/" + std::to_string(i) + " size");
    }
  } catch (const H5::Exception& e) {
    throw InputError("checkpoint '" + path +
                     "' cannot be read (truncated or corrupt): " + e.getDetailMsg());
  }
  return ckpt;
}

// A file without the digest header (a legacy version 1-2 checkpoint, or a damaged one) goes to
// HDF5 unchecked, and some damaged files crash or hang the HDF5 library (fuzz/known/checkpoint).
// So it is first read in a forked child with a time limit: only a file the child read cleanly
// is read here. (A child that cannot fork falls back to reading directly.)
void probe_unsealed_checkpoint(const std::string& path) {
  const unsigned seconds = probe_seconds();
  std::fflush(nullptr);
  const pid_t child = ::fork();
  if (child < 0) return;
  if (child == 0) {
    ::alarm(seconds);
    int code = 0;
    try {
      parse_hdf5_checkpoint(path, Envelope::kPlainHdf5);
    } catch (...) {
      code = 3;  // an ordinary read error: the parent meets it again and reports it
    }
    ::_exit(code);
  }
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    throw InputError("checkpoint '" + path + "' is damaged: reading it " +
                     (sig == SIGALRM
                          ? "hung the HDF5 library (no answer in " + std::to_string(seconds) + " s)"
                          : "crashed the HDF5 library (signal " + std::to_string(sig) + ")") +
                     "; restore the run folder from a backup");
  }
}

}  // namespace

Checkpoint read_checkpoint(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError("checkpoint '" + path + "' does not exist");
  if (fs::is_directory(path, ec)) {
    throw InputError("checkpoint '" + path + "' is a folder, not a checkpoint file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("checkpoint '" + path + "' cannot be opened");
  const std::uint64_t file_size = fs::file_size(path, ec);
  if (ec) throw InputError("checkpoint '" + path + "' cannot be read");
  std::string head(kUserBlock, '\0');  // the envelope is told by the first bytes
  in.read(head.data(), static_cast<std::streamsize>(kUserBlock));
  head.resize(static_cast<std::size_t>(std::max<std::streamsize>(0, in.gcount())));
  if (in.bad()) throw InputError("checkpoint '" + path + "' cannot be read");
  in.clear();
  const Envelope envelope = envelope_of(head);
  if (envelope == Envelope::kOther) {
    throw InputError("checkpoint '" + path + "' is not an HDF5 file (truncated or foreign)");
  }
  if (envelope == Envelope::kSealed) {
    check_seal(in, file_size, path);
  } else {
    probe_unsealed_checkpoint(path);
  }
  return parse_hdf5_checkpoint(path, envelope);
}

}  // namespace mixme
