// `task:` (optional): the motion `ccert simulate` asks the reference controller for, a
// desired Cartesian velocity of one point on a link, piecewise in time. The analyses do not
// read it; it is checked against the robot (the link must exist and be moved by an active
// joint) so that a mistake is found by `ccert lint`, not after a long simulation.
#include <cmath>
#include <string>

#include "constraints/internal/case_loader.h"

namespace ccert::constraints::internal {

namespace {

// Names of the robot's links, for the message of an unknown link.
std::string LinkList(const model::RobotModel& robot) {
  std::string out;
  for (const model::Link& link : robot.links()) out += (out.empty() ? "" : ", ") + link.name;
  return out;
}

}  // namespace

bool CaseLoader::ReadTaskPoint(const Value& value, const Case& c, TaskSpec* out) {
  const MapReader map(source_, value, {"link", "xyz"});
  if (!map.ok()) return false;
  bool ok = true;
  if (auto link = map.Required("link")) {
    if (auto name = ReadString(source_, *link)) {
      out->link = *name;
      out->link_index = c.robot.FindLink(*name);
      if (out->link_index < 0) {
        Error(*link, "task.point.link: the robot has no link '" + *name + "'; its links are " +
                         LinkList(c.robot));
        ok = false;
      }
    } else {
      ok = false;
    }
  } else {
    ok = false;
  }
  if (auto xyz = map.Optional("xyz")) {
    auto point = ReadVector3(*xyz);
    ok = Store(point, &out->point) && ok;
  }
  bool moved = false;
  if (ok) {
    for (int joint : c.robot.active_joints()) {
      moved =
          moved || c.robot.IsAncestorLink(c.robot.joints()[static_cast<size_t>(joint)].child_link,
                                          out->link_index);
    }
  }
  if (ok && !moved) {
    Error(*map.Optional("link"), "task.point.link: no active joint moves link '" + out->link +
                                     "', so the controller cannot move the task point");
    ok = false;
  }
  return ok;
}

std::optional<TaskSegment> CaseLoader::ReadTaskSegment(const Value& value, double previous_end) {
  const MapReader map(source_, value, {"until", "velocity", "target", "gain", "max_speed"});
  if (!map.ok()) return std::nullopt;
  TaskSegment out;
  out.where = source_.Where(value.mark);
  bool ok = true;
  if (auto until = map.Required("until")) {
    if (auto number = ReadNumber(source_, *until)) {
      out.until = *number;
      if (!(*number > previous_end)) {
        Error(*until, until->path + " must be after the previous segment's end (" +
                          model::FormatShortest(previous_end) + " s), got " +
                          model::FormatShortest(*number) + " [s]");
        ok = false;
      }
    } else {
      ok = false;
    }
  } else {
    ok = false;
  }
  const std::optional<Value> velocity = map.Optional("velocity");
  const std::optional<Value> target = map.Optional("target");
  if (velocity && target) {
    Error(*target, target->path + ": a segment has either a velocity or a target, not both");
    return std::nullopt;
  }
  if (!velocity && !target) {
    Error(value, value.path +
                     ": a segment needs velocity: [vx, vy, vz] (m/s, world frame) or "
                     "target: [x, y, z] (m, world frame)");
    return std::nullopt;
  }
  const auto positive = [&](const char* key, double* target_value) {
    std::optional<Value> v = map.Optional(key);
    if (!v) return;
    if (!velocity) {
      auto number = ReadNumber(source_, *v);
      if (!number) {
        ok = false;
      } else if (!(*number > 0.0)) {
        Error(*v, v->path + " must be > 0, got " + model::FormatShortest(*number));
        ok = false;
      } else {
        *target_value = *number;
      }
      return;
    }
    Error(*v, v->path + " applies to a segment with a target, not to one with a velocity");
    ok = false;
  };
  if (velocity) {
    out.kind = TaskSegmentKind::kVelocity;
    ok = Store(ReadVector3(*velocity), &out.velocity) && ok;
  } else {
    out.kind = TaskSegmentKind::kTarget;
    ok = Store(ReadVector3(*target), &out.target) && ok;
  }
  positive("gain", &out.gain);
  positive("max_speed", &out.max_speed);
  if (!ok) return std::nullopt;
  return out;
}

bool CaseLoader::ReadTask(const Value& value, Case* out) {
  const MapReader map(source_, value, {"point", "regularisation", "segments"});
  if (!map.ok()) return false;
  TaskSpec task;
  task.where = source_.Where(value.mark);
  bool ok = true;
  if (auto point = map.Required("point")) {
    ok = ReadTaskPoint(*point, *out, &task) && ok;
  } else {
    ok = false;
  }
  if (auto eps = map.Optional("regularisation")) {
    if (auto number = ReadNumber(source_, *eps)) {
      if (!(*number > 0.0)) {
        Error(*eps,
              "task.regularisation must be > 0 [m²/rad²] (it makes the QP strictly "
              "convex), got " +
                  model::FormatShortest(*number));
        ok = false;
      } else {
        task.regularisation = *number;
      }
    } else {
      ok = false;
    }
  }
  if (auto segments = map.Required("segments")) {
    if (auto items = ReadSequence(source_, *segments)) {
      if (items->empty()) {
        Error(*segments, "task.segments must list at least one segment");
        ok = false;
      }
      double end = 0.0;
      for (const Value& item : *items) {
        std::optional<TaskSegment> segment = ReadTaskSegment(item, end);
        if (!segment) {
          ok = false;
          continue;
        }
        end = segment->until;
        task.segments.push_back(*segment);
      }
    } else {
      ok = false;
    }
  } else {
    ok = false;
  }
  if (!ok) return false;
  out->task = std::move(task);
  return true;
}

}  // namespace ccert::constraints::internal
