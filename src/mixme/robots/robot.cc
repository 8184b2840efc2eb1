#include "mixme/robots/robot.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <utility>

#include "mixme/core/error.h"
#include "mixme/robots/feet_contact.h"
#include "mixme/robots/model_path.h"

namespace mixme {
namespace {

// MuJoCo's warning callback is one process-wide pointer. Diverging episodes on many threads
// would each print; instead the first few are printed and every one is counted.
constexpr std::uint64_t kPrintedWarnings = 5;
std::atomic<std::uint64_t> g_warning_count{0};

void route_warning(const char* message) {
  const std::uint64_t n = g_warning_count.fetch_add(1, std::memory_order_relaxed);
  if (n < kPrintedWarnings) {
    std::fprintf(stderr, "MuJoCo warning: %s\n", message);
  } else if (n == kPrintedWarnings) {
    std::fprintf(stderr, "MuJoCo warning: further warnings are counted, not printed\n");
  }
}

// MuJoCo's default error handler writes MUJOCO_LOG.TXT into the working folder and, on a
// terminal, waits for Enter before exiting: a failed allocation under `ulimit -v` hung a run.
// Ours writes nothing and throws, so the error reaches the caller like any other.
[[noreturn]] void route_error(const char* message) {
  throw MujocoError(std::string("MuJoCo error: ") + message);
}

void install_warning_handler() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_warning = route_warning;
    mju_user_error = route_error;
  });
}

bool all_finite(const mjtNum* values, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(values[i])) return false;
  }
  return true;
}

std::vector<std::string> names_of(const mjModel* m, mjtObj type, int count) {
  std::vector<std::string> names;
  for (int i = 0; i < count; ++i) {
    const char* name = mj_id2name(m, type, i);
    names.push_back(name ? std::string(name) : std::string("#").append(std::to_string(i)));
  }
  return names;
}

// MuJoCo resets the data (mj_resetData clears warnings, then counts the one it raised) when
// it meets a bad qpos, qvel or qacc.
constexpr int kDivergenceWarnings[] = {mjWARN_BADQPOS, mjWARN_BADQVEL, mjWARN_BADQACC};

}  // namespace

void install_mujoco_handlers() { install_warning_handler(); }

std::uint64_t mujoco_warning_count() { return g_warning_count.load(std::memory_order_relaxed); }

DataPtr Robot::make_data() const { return DataPtr(mj_makeData(model_.get()), mj_deleteData); }

namespace {

void check_perturbation(const Perturbation& p) {
  if (!std::isfinite(p.gravity) || p.gravity < 0.0) {
    throw InputError("perturbation.gravity must be a finite multiplier >= 0, got " +
                     std::to_string(p.gravity));
  }
  if (!std::isfinite(p.leg_strength) || p.leg_strength < 0.0) {
    throw InputError("perturbation.leg_strength must be a finite multiplier >= 0, got " +
                     std::to_string(p.leg_strength));
  }
}

// Gravity multiplier and integrator choice of the options, applied to a freshly loaded model.
void apply_model_options(mjModel* m, const RobotOptions& options) {
  for (int k = 0; k < 3; ++k) m->opt.gravity[k] *= options.perturbation.gravity;
  apply_integrator(options.integrator, m);
}

}  // namespace

void Robot::load_model(const std::string& file, const RobotOptions& options) {
  install_warning_handler();
  check_perturbation(options.perturbation);
  const std::string path = find_model_file(file);
  char error[1024] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
  if (!m) throw InputError("model " + path + " does not compile: " + error);
  model_.reset(m);
  options_ = options;
  apply_model_options(model_.get(), options);
}

void Robot::load_model_xml(const std::string& xml, const std::string& label,
                           const RobotOptions& options) {
  install_warning_handler();
  check_perturbation(options.perturbation);
  // MuJoCo 2.2 parses only files: the text goes into a one-file virtual file system.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const std::string file = label + ".xml";
  if (mj_makeEmptyFileVFS(vfs.get(), file.c_str(), static_cast<int>(xml.size())) != 0) {
    throw std::runtime_error("model " + label + ": MuJoCo's virtual file system is full");
  }
  const int slot = mj_findFileVFS(vfs.get(), file.c_str());
  std::memcpy(vfs->filedata[slot], xml.data(), xml.size());
  char error[1024] = "";
  mjModel* m = mj_loadXML(file.c_str(), vfs.get(), error, sizeof(error));
  mj_deleteVFS(vfs.get());
  if (!m) throw InputError("generated model " + label + " does not compile: " + error);
  model_.reset(m);
  options_ = options;
  apply_model_options(model_.get(), options);
}

void Robot::set_feet(const std::vector<std::string>& bodies) {
  if (!model_) throw std::logic_error("Robot::set_feet before load_model");
  foot_bodies_.clear();
  for (const std::string& name : bodies) {
    const int id = mj_name2id(model_.get(), mjOBJ_BODY, name.c_str());
    if (id < 0)
      fail_unknown(name_ + " foot body", name, names_of(model_.get(), mjOBJ_BODY, model_->nbody));
    foot_bodies_.push_back(id);
  }
  event_names_ = bodies;
}

void Robot::set_leg(const std::vector<std::string>& actuators) {
  if (!model_) throw std::logic_error("Robot::set_leg before load_model");
  std::vector<int> ids;
  for (const std::string& name : actuators) {
    const int id = mj_name2id(model_.get(), mjOBJ_ACTUATOR, name.c_str());
    if (id < 0) {
      fail_unknown(name_ + " leg actuator", name,
                   names_of(model_.get(), mjOBJ_ACTUATOR, model_->nu));
    }
    if (std::find(ids.begin(), ids.end(), id) != ids.end()) {
      throw InputError(name_ + " leg actuator '" + name + "' listed twice");
    }
    ids.push_back(id);
  }
  // The gears are scaled in place, so a second call would scale them again.
  if (!leg_actuators_.empty()) throw std::logic_error("Robot::set_leg called twice");
  leg_actuators_ = std::move(ids);
  const double strength = options_.perturbation.leg_strength;
  for (int id : leg_actuators_) {
    for (int k = 0; k < 6; ++k) model_->actuator_gear[6 * id + k] *= strength;
  }
}

StepResult Robot::simulate(mjData* d, const double* action) const {
  const mjModel* m = model_.get();
  StepResult result;
  if (!all_finite(action, m->nu)) {
    result.diverged = result.terminated = true;
    return result;
  }
  for (int i = 0; i < m->nu; ++i) d->ctrl[i] = action[i];
  for (int s = 0; s < frame_skip_; ++s) {
    for (int w : kDivergenceWarnings) d->warning[w].number = 0;
    mj_step(m, d);
    bool reset_by_mujoco = false;
    for (int w : kDivergenceWarnings) reset_by_mujoco |= d->warning[w].number > 0;
    if (reset_by_mujoco || !all_finite(d->qpos, m->nq) || !all_finite(d->qvel, m->nv) ||
        !all_finite(d->qacc, m->nv)) {
      result.diverged = result.terminated = true;
      return result;
    }
    result.event_mask |= feet_touching_floor(m, d, foot_bodies_);
  }
  if (reward_reads_contact_forces_ || observes_contact_forces()) {
    mj_rnePostConstraint(m, d);
  }
  return result;
}

void Robot::reset(mjData* d, Rng& rng) const {
  reset_state(d, rng);
  // mj_forward leaves cfrc_ext stale; the first observation must read the reset state's.
  if (observes_contact_forces()) mj_rnePostConstraint(model_.get(), d);
}

bool Robot::observes_contact_forces() const {
  if (full_view_.needs_contact_forces()) return true;
  for (const std::vector<ObsField>& depth : graph_.categories) {
    if (std::find(depth.begin(), depth.end(), ObsField::kCfrcExt) != depth.end()) return true;
  }
  return false;
}

}  // namespace mixme
