#include "mixme/robots/descriptor.h"

#include <iterator>
#include <stdexcept>
#include <utility>

#include "mixme/core/error.h"
#include "mixme/core/name_table.h"
#include "mixme/robots/registry.h"

namespace mixme {

// The built-in descriptors, one entry each, defined in <name>_descriptor.cc. The first is
// the default. Append only: the order is the one users see.
extern const DescriptorDef kFeetContactDescriptor;
extern const DescriptorDef kFinalXyDescriptor;
constexpr DescriptorKind kDescriptorTable[] = {
    &kFeetContactDescriptor,
    &kFinalXyDescriptor,
};

namespace {

std::vector<DescriptorKind>& registered() {
  static std::vector<DescriptorKind> defs;
  return defs;
}

std::string join_names(const std::vector<std::string>& names) {
  return names.empty() ? std::string("none") : join_choices(names);
}

}  // namespace

std::vector<DescriptorKind> descriptor_table() {
  std::vector<DescriptorKind> table(std::begin(kDescriptorTable), std::end(kDescriptorTable));
  table.insert(table.end(), registered().begin(), registered().end());
  return table;
}

std::vector<std::string> descriptor_kind_names() { return table_names(descriptor_table()); }

const char* descriptor_kind_name(DescriptorKind kind) { return kind ? kind->name : "unknown"; }

std::string descriptor_kind_help() { return table_help(descriptor_table()); }

DescriptorKind default_descriptor_kind() { return kDescriptorTable[0]; }

DescriptorKind parse_descriptor_kind(const std::string& name) {
  for (DescriptorKind kind : descriptor_table()) {
    if (name == kind->name) return kind;
  }
  fail_unknown("descriptor", name, descriptor_kind_names());
}

void register_descriptor(const DescriptorDef& def) {
  for (DescriptorKind kind : descriptor_table()) {
    if (std::string(kind->name) == def.name) {
      throw std::logic_error(std::string("descriptor '") + def.name + "' is registered twice");
    }
  }
  registered().push_back(&def);
}

bool try_make_descriptor(const Robot& robot, DescriptorKind kind, Descriptor* out) {
  Descriptor d;
  d.kind = kind;
  if (!kind->define(robot, &d).empty()) return false;
  if (d.low.size() != d.dim() || d.high.size() != d.dim()) {
    throw std::logic_error(std::string("descriptor ") + kind->name +
                           ": define() gave bounds of another size than its names");
  }
  *out = std::move(d);
  return true;
}

std::vector<std::string> robots_providing(DescriptorKind kind) {
  std::vector<std::string> robots;
  for (const std::string& name : robot_names()) {
    Descriptor unused;
    if (kind->define(*make_robot(name), &unused).empty()) robots.push_back(name);
  }
  return robots;
}

Descriptor make_descriptor(const Robot& robot, DescriptorKind kind) {
  Descriptor d;
  if (try_make_descriptor(robot, kind, &d)) return d;
  const std::string reason = kind->define(robot, &d);
  std::vector<std::string> provided;
  for (DescriptorKind other : descriptor_table()) {
    Descriptor unused;
    if (other != kind && other->define(robot, &unused).empty()) provided.push_back(other->name);
  }
  throw InputError("descriptor " + std::string(kind->name) + ": robot '" + robot.name() + "' " +
                   reason + "; descriptors " + robot.name() + " provides: " + join_names(provided) +
                   "; robots that provide " + kind->name + ": " +
                   join_names(robots_providing(kind)));
}

}  // namespace mixme
