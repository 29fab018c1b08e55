// RobotModel::FromUrdfFile / FromUrdfString. TinyXML reads the document first (locations of
// every element, our own checks of every number, collision elements including <capsule>);
// urdfdom then parses joints and the tree from a copy without <collision>, <visual> and
// <inertial> elements. Collisions are read here because urdfdom silently drops every
// collision element of a link with a <capsule> (DESIGN.md §7) and reports no locations.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include "model/internal/robot_model_builder.h"
#include "model/mesh_loader.h"
#include "model/robot_model.h"
#include "model/text_file.h"

namespace ccert::model {
namespace {

// Deepest element nesting a URDF may have: TinyXML and urdfdom recurse once per level, and a
// file of tens of thousands of nested elements overflowed the stack. A URDF needs ~5.
constexpr int kMaxXmlDepth = 100;

// Line and column (1-based) of the first start tag nested deeper than kMaxXmlDepth, by a
// scan of the text that skips comments, CDATA, declarations and quoted attribute values;
// {0, 0} when there is none. Malformed XML is left to the parser.
std::pair<int, int> TooDeepElement(const std::string& xml) {
  int depth = 0, line = 1;
  size_t line_start = 0;
  auto skip_to = [&](size_t from, const char* end) {
    const size_t at = xml.find(end, from);
    const size_t stop = at == std::string::npos ? xml.size() : at + std::strlen(end);
    for (size_t k = from; k < stop; ++k)
      if (xml[k] == '\n') {
        ++line;
        line_start = k + 1;
      }
    return stop;
  };
  for (size_t i = 0; i < xml.size();) {
    if (xml[i] == '\n') {
      ++line;
      line_start = ++i;
      continue;
    }
    if (xml[i] != '<') {
      ++i;
      continue;
    }
    if (xml.compare(i, 4, "<!--") == 0) {
      i = skip_to(i, "-->");
    } else if (xml.compare(i, 9, "<![CDATA[") == 0) {
      i = skip_to(i, "]]>");
    } else if (i + 1 < xml.size() && (xml[i + 1] == '?' || xml[i + 1] == '!')) {
      i = skip_to(i, ">");
    } else if (i + 1 < xml.size() && xml[i + 1] == '/') {
      --depth;
      i = skip_to(i, ">");
    } else {
      const int tag_line = line;
      const int tag_column = static_cast<int>(i - line_start) + 1;
      size_t k = i + 1;
      char quote = 0;
      for (; k < xml.size() && (quote != 0 || xml[k] != '>'); ++k) {
        if (quote == 0 && (xml[k] == '"' || xml[k] == '\'')) {
          quote = xml[k];
        } else if (xml[k] == quote) {
          quote = 0;
        }
        if (xml[k] == '\n') {
          ++line;
          line_start = k + 1;
        }
      }
      if (k >= xml.size()) break;
      if (xml[k - 1] != '/' && ++depth > kMaxXmlDepth) return {tag_line, tag_column};
      i = k + 1;
    }
  }
  return {0, 0};
}

// Where a xacro file shows itself, as a 1-based line and column and what was found there:
// a name ending in .xacro (line 1), xmlns:xacro, or a ${…} / $(…) outside comments; {0, 0}
// when there is none. urdfdom would read such a file with its macros unexpanded.
struct XacroSign {
  int line = 0;
  int column = 0;
  std::string what;
};

XacroSign FindXacro(const std::string& xml, const std::string& file_name) {
  if (std::filesystem::path(file_name).extension() == ".xacro") {
    return {1, 1, "the file name ends in .xacro"};
  }
  int line = 1;
  size_t line_start = 0;
  for (size_t i = 0; i < xml.size(); ++i) {
    if (xml[i] == '\n') {
      ++line;
      line_start = i + 1;
    } else if (xml.compare(i, 4, "<!--") == 0) {
      const size_t end = xml.find("-->", i);
      const size_t stop = end == std::string::npos ? xml.size() : end + 3;
      for (; i + 1 < stop; ++i)
        if (xml[i] == '\n') {
          ++line;
          line_start = i + 1;
        }
    } else if (xml.compare(i, 11, "xmlns:xacro") == 0) {
      return {line, static_cast<int>(i - line_start) + 1, "xmlns:xacro"};
    } else if (xml[i] == '$' && i + 1 < xml.size() && (xml[i + 1] == '{' || xml[i + 1] == '(')) {
      return {line, static_cast<int>(i - line_start) + 1,
              std::string("a xacro expression '") + (xml[i + 1] == '{' ? "${...}'" : "$(...)'")};
    }
  }
  return {};
}

// The error of a URDF of `size` bytes, more than kMaxUrdfBytes.
std::string TooLargeMessage(std::uintmax_t size) {
  return "the URDF is " + std::to_string(size) + " bytes; at most " +
         std::to_string(kMaxUrdfBytes) +
         " (16 MiB) are read (a robot's URDF without meshes is a few hundred kB)";
}

// Collects urdfdom's console_bridge messages while it parses.
class CapturingOutputHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char* /*filename*/,
           int /*line*/) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages.push_back({level, text});
  }
  std::vector<std::pair<console_bridge::LogLevel, std::string>> messages;
};

std::mutex& ConsoleBridgeMutex() {
  static std::mutex mutex;
  return mutex;
}

class UrdfReader {
 public:
  UrdfReader(const std::string& xml, const std::string& file_name,
             const ActiveJointSelection& selection, const PackageSearch& packages)
      : xml_(xml),
        file_name_(file_name),
        selection_(selection),
        packages_(packages),
        builder_("", file_name, xml) {}

  LoadResult<RobotModel> Read();

 private:
  SourceLocation At(const TiXmlNode* node) const {
    return {file_name_, node->Row(), node->Column()};
  }
  void Error(const TiXmlNode* node, const std::string& message) {
    builder_.Error(At(node), message, &result_.diagnostics);
  }
  // Parses `count` whitespace-separated finite numbers of attribute `name` of `element`.
  // Returns false (after an error naming `owner`) when absent-and-required or malformed.
  bool Numbers(const TiXmlElement* element, const char* name, int count, bool required,
               const std::string& owner, double* out);
  bool ReadOrigin(const TiXmlElement* parent, const std::string& owner, Eigen::Isometry3d* origin);
  // Steps of Read: the XML document and its <robot>, our scan of links and joints (with the
  // link indices by name), urdfdom's parse, and one joint from what urdfdom read.
  const TiXmlElement* ParseDocument(TiXmlDocument* document);
  std::map<std::string, int> ScanRobot(const TiXmlElement* robot);
  // A link with two parent joints and a cycle of joints, before urdfdom reads the tree (it
  // leaks memory on a cycle).
  void CheckTree(const std::map<std::string, int>& link_index);
  urdf::ModelInterfaceSharedPtr ParseWithUrdfdom(const TiXmlDocument& document,
                                                 const SourceLocation& robot_where);
  SourceLocation CitedElement(const std::string& text, const SourceLocation& robot_where) const;
  struct JointInfo;
  std::optional<Joint> MakeJoint(const JointInfo& info, const urdf::ModelInterface& urdf,
                                 const std::map<std::string, int>& link_index);
  void ScanLink(const TiXmlElement* element);
  void ScanJoint(const TiXmlElement* element);
  void ReadCollision(const TiXmlElement* element, const std::string& link_name,
                     std::vector<CollisionElement>* collisions);
  std::string ResolveMesh(const std::string& filename) const;

  const std::string& xml_;
  const std::string& file_name_;
  const ActiveJointSelection& selection_;
  const PackageSearch& packages_;
  RobotModelBuilder builder_;
  LoadResult<RobotModel> result_;

  struct LinkInfo {
    std::string name;
    const TiXmlElement* element;
    std::vector<CollisionElement> collisions;
  };
  struct JointInfo {
    std::string name;
    const TiXmlElement* element;
    std::string parent, child;
  };
  std::vector<LinkInfo> links_;
  std::vector<JointInfo> joints_;
};

bool UrdfReader::Numbers(const TiXmlElement* element, const char* name, int count, bool required,
                         const std::string& owner, double* out) {
  const char* text = element->Attribute(name);
  const std::string what = owner + ": <" + element->ValueStr() + "> attribute " + Quoted(name);
  if (text == nullptr) {
    if (required) Error(element, what + " is missing");
    return !required;
  }
  const std::string value(text);
  const char* p = value.c_str();
  const char* end = p + value.size();
  int n = 0;
  auto skip = [&] {
    while (p < end && std::isspace(static_cast<unsigned char>(*p))) ++p;
  };
  skip();
  while (p < end) {
    double x = 0.0;
    const auto parsed = std::from_chars(p, end, x);
    if (parsed.ec != std::errc() || n == count) {
      n = -1;
      break;
    }
    if (!std::isfinite(x)) {
      Error(element, what + " must be finite, got " + Quoted(value));
      return false;
    }
    out[n++] = x;
    p = parsed.ptr;
    if (p < end && !std::isspace(static_cast<unsigned char>(*p))) {
      n = -1;
      break;
    }
    skip();
  }
  if (n != count) {
    Error(element, what + " must be " +
                       (count == 1 ? std::string("a number") : std::to_string(count) + " numbers") +
                       ", got " + Quoted(value));
    return false;
  }
  return true;
}

bool UrdfReader::ReadOrigin(const TiXmlElement* parent, const std::string& owner,
                            Eigen::Isometry3d* origin) {
  origin->setIdentity();
  const TiXmlElement* element = parent->FirstChildElement("origin");
  if (element == nullptr) return true;
  double xyz[3] = {0, 0, 0};
  double rpy[3] = {0, 0, 0};
  // Both read (each reports its own errors) before either result is used.
  const bool xyz_ok = Numbers(element, "xyz", 3, false, owner, xyz);
  const bool rpy_ok = Numbers(element, "rpy", 3, false, owner, rpy);
  const bool ok = xyz_ok && rpy_ok;
  origin->translation() = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
  // URDF: fixed-axis roll about x, then pitch about y, then yaw about z.
  origin->linear() = (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) *
                      Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
                      Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
                         .toRotationMatrix();
  return ok;
}

std::string UrdfReader::ResolveMesh(const std::string& filename) const {
  std::string path = filename;
  if (path.rfind("file://", 0) == 0) path = path.substr(7);
  std::filesystem::path p(path);
  if (p.is_relative()) p = std::filesystem::path(file_name_).parent_path() / p;
  return p.lexically_normal().string();
}

void UrdfReader::ReadCollision(const TiXmlElement* element, const std::string& link_name,
                               std::vector<CollisionElement>* collisions) {
  CollisionElement collision;
  if (const char* name = element->Attribute("name")) collision.name = name;
  collision.where = At(element);
  const std::string owner =
      (collision.name.empty() ? std::string("collision") : "collision " + Quoted(collision.name)) +
      " of link " + Quoted(link_name);
  bool ok = ReadOrigin(element, owner, &collision.origin);
  const TiXmlElement* geometry = element->FirstChildElement("geometry");
  if (geometry == nullptr) {
    Error(element, owner + ": missing <geometry>");
    return;
  }
  const TiXmlElement* shape_element = geometry->FirstChildElement();
  if (shape_element == nullptr) {
    Error(geometry, owner + ": <geometry> is empty");
    return;
  }
  if (shape_element->NextSiblingElement() != nullptr) {
    Error(shape_element->NextSiblingElement(), owner + ": <geometry> has more than one shape");
    return;
  }
  Shape& shape = collision.shape;
  const std::string type = shape_element->ValueStr();
  if (type == "box") {
    shape.kind = ShapeKind::kBox;
    ok &= Numbers(shape_element, "size", 3, true, owner, shape.size.data());
  } else if (type == "sphere") {
    shape.kind = ShapeKind::kSphere;
    ok &= Numbers(shape_element, "radius", 1, true, owner, &shape.radius);
  } else if (type == "cylinder" || type == "capsule") {
    shape.kind = type == "cylinder" ? ShapeKind::kCylinder : ShapeKind::kCapsule;
    ok &= Numbers(shape_element, "radius", 1, true, owner, &shape.radius);
    ok &= Numbers(shape_element, "length", 1, true, owner, &shape.length);
  } else if (type == "mesh") {
    shape.kind = ShapeKind::kMesh;
    ok &= Numbers(shape_element, "scale", 3, false, owner, shape.mesh_scale.data());
    const char* filename = shape_element->Attribute("filename");
    if (filename == nullptr || *filename == '\0') {
      Error(shape_element, owner + ": <mesh> attribute 'filename' is missing");
      return;
    }
    if (IsPackageUri(filename)) {
      std::string error;
      std::optional<std::string> path = ResolvePackageUri(filename, packages_, &error);
      if (!path) {
        Error(shape_element, owner + ": mesh " + error);
        return;
      }
      shape.mesh_path = *path;
    } else if (std::string(filename).find("://") != std::string::npos &&
               std::string(filename).rfind("file://", 0) != 0) {
      Error(shape_element, owner + ": mesh URI '" + filename +
                               "' is not supported; give a path relative to the URDF file, a "
                               "file:// or a package:// URI");
      return;
    } else {
      shape.mesh_path = ResolveMesh(filename);
    }
  } else {
    Error(shape_element, owner + ": unsupported geometry <" + type +
                             "> (expected box, sphere, cylinder, capsule or mesh)");
    return;
  }
  if (!ok) return;
  const int errors_before = result_.diagnostics.error_count();
  CheckShape(builder_, owner, shape, At(shape_element), &result_.diagnostics);
  // Load the mesh now, so a file that exists but does not load is reported with the URDF
  // line that names it, not later when a collision scene is built.
  if (shape.kind == ShapeKind::kMesh && result_.diagnostics.error_count() == errors_before) {
    LoadMesh(&shape, At(shape_element), &result_.diagnostics);
  }
  collisions->push_back(std::move(collision));
}

void UrdfReader::ScanLink(const TiXmlElement* element) {
  const char* name = element->Attribute("name");
  if (name == nullptr || *name == '\0') {
    Error(element, "<link> has no 'name' attribute");
    return;
  }
  LinkInfo info{name, element, {}};
  for (const TiXmlElement* child = element->FirstChildElement("collision"); child != nullptr;
       child = child->NextSiblingElement("collision")) {
    ReadCollision(child, info.name, &info.collisions);
  }
  links_.push_back(std::move(info));
}

void UrdfReader::ScanJoint(const TiXmlElement* element) {
  const char* name_attr = element->Attribute("name");
  if (name_attr == nullptr || *name_attr == '\0') {
    Error(element, "<joint> has no 'name' attribute");
    return;
  }
  const std::string name = name_attr;
  const std::string owner = "joint " + Quoted(name);
  const char* type_attr = element->Attribute("type");
  const std::string type = type_attr == nullptr ? "" : type_attr;
  if (type_attr == nullptr) {
    Error(element, owner + " has no 'type' attribute");
  } else if (type == "floating" || type == "planar") {
    Error(element, owner + ": " + type +
                       " joints are not supported (only revolute, continuous, prismatic and "
                       "fixed)");
  } else if (type != "revolute" && type != "continuous" && type != "prismatic" && type != "fixed") {
    Error(element, owner + ": unknown joint type '" + type +
                       "' (expected revolute, continuous, prismatic or fixed)");
  }
  JointInfo info{name, element, "", ""};
  for (auto [tag, out] : {std::pair<const char*, std::string*>{"parent", &info.parent},
                          std::pair<const char*, std::string*>{"child", &info.child}}) {
    const TiXmlElement* link = element->FirstChildElement(tag);
    const char* link_name = link == nullptr ? nullptr : link->Attribute("link");
    if (link_name == nullptr) {
      Error(link == nullptr ? element : link, owner + ": missing <" + tag + " link=\"...\"/>");
    } else {
      *out = link_name;
    }
  }
  Eigen::Isometry3d origin;
  ReadOrigin(element, owner, &origin);
  if (const TiXmlElement* axis = element->FirstChildElement("axis")) {
    double xyz[3];
    Numbers(axis, "xyz", 3, true, owner, xyz);
  }
  const TiXmlElement* limit = element->FirstChildElement("limit");
  const bool bounded = type == "revolute" || type == "prismatic";
  if (limit == nullptr && bounded) {
    Error(element, owner + ": a " + type + " joint needs <limit lower upper velocity effort>");
  } else if (limit != nullptr) {
    double value;
    Numbers(limit, "lower", 1, bounded, owner, &value);
    Numbers(limit, "upper", 1, bounded, owner, &value);
    Numbers(limit, "velocity", 1, true, owner, &value);
    Numbers(limit, "effort", 1, true, owner, &value);
  }
  if (const TiXmlElement* mimic = element->FirstChildElement("mimic")) {
    Error(mimic, owner + ": <mimic> joints are not supported");
  }
  joints_.push_back(std::move(info));
}

LoadResult<RobotModel> UrdfReader::Read() {
  TiXmlDocument document;
  const TiXmlElement* robot = ParseDocument(&document);
  if (robot == nullptr) return std::move(result_);
  const SourceLocation robot_where = At(robot);
  const std::string robot_name = robot->Attribute("name");
  const std::map<std::string, int> link_index = ScanRobot(robot);
  if (result_.diagnostics.has_errors()) return std::move(result_);
  const urdf::ModelInterfaceSharedPtr urdf = ParseWithUrdfdom(document, robot_where);
  if (urdf == nullptr) return std::move(result_);
  builder_ = RobotModelBuilder(robot_name, file_name_, xml_);
  for (LinkInfo& info : links_) {
    Link link;
    link.name = info.name;
    link.collisions = std::move(info.collisions);
    link.where = At(info.element);
    builder_.AddLink(std::move(link));
  }
  for (const JointInfo& info : joints_) {
    std::optional<Joint> joint = MakeJoint(info, *urdf, link_index);
    if (joint) builder_.AddJoint(std::move(*joint));
  }
  if (result_.diagnostics.has_errors()) return std::move(result_);
  result_.value = builder_.Build(selection_, robot_where, &result_.diagnostics);
  return std::move(result_);
}

const TiXmlElement* UrdfReader::ParseDocument(TiXmlDocument* document) {
  if (static_cast<long long>(xml_.size()) > kMaxUrdfBytes) {
    result_.diagnostics.Error({file_name_, 1, 1}, TooLargeMessage(xml_.size()));  // no line
    return nullptr;
  }
  if (const auto [line, column] = FirstInvalidUtf8(xml_); line > 0) {
    builder_.Error({file_name_, line, column}, "the URDF is not valid UTF-8 here",
                   &result_.diagnostics);
    return nullptr;
  }
  if (const XacroSign xacro = FindXacro(xml_, file_name_); xacro.line > 0) {
    builder_.Error({file_name_, xacro.line, xacro.column},
                   xacro.what +
                       ": this is a xacro file, not a URDF; run xacro first: xacro in.urdf.xacro "
                       "> out.urdf",
                   &result_.diagnostics);
    return nullptr;
  }
  if (const auto [line, column] = TooDeepElement(xml_); line > 0) {
    builder_.Error({file_name_, line, column},
                   "elements nested deeper than " + std::to_string(kMaxXmlDepth) +
                       " levels; a URDF needs a handful",
                   &result_.diagnostics);
    return nullptr;
  }
  document->SetTabSize(1);
  document->Parse(xml_.c_str(), nullptr, TIXML_ENCODING_UTF8);
  if (document->Error()) {
    const SourceLocation where{file_name_, document->ErrorRow(), document->ErrorCol()};
    builder_.Error(where, std::string("malformed XML: ") + document->ErrorDesc(),
                   &result_.diagnostics);
    return nullptr;
  }
  const TiXmlElement* robot = document->RootElement();
  if (robot == nullptr || robot->ValueStr() != "robot") {
    const SourceLocation where = robot == nullptr ? SourceLocation{file_name_, 0, 0} : At(robot);
    builder_.Error(where, "the root element must be <robot>", &result_.diagnostics);
    return nullptr;
  }
  const char* robot_name = robot->Attribute("name");
  if (robot_name == nullptr || *robot_name == '\0') {
    Error(robot, "<robot> has no 'name' attribute");
    return nullptr;
  }
  return robot;
}

std::map<std::string, int> UrdfReader::ScanRobot(const TiXmlElement* robot) {
  int num_links = 0, num_joints = 0;
  for (const TiXmlElement* child = robot->FirstChildElement(); child != nullptr;
       child = child->NextSiblingElement()) {
    if (child->ValueStr() == "link" && ++num_links > kMaxRobotLinks) {
      Error(child, "more than " + std::to_string(kMaxRobotLinks) +
                       " links; ccert reads at most that many (a humanoid has ~60)");
      return {};
    }
    if (child->ValueStr() == "joint" && ++num_joints > kMaxRobotJoints) {
      Error(child, "more than " + std::to_string(kMaxRobotJoints) +
                       " joints; ccert reads at most that many (a humanoid has ~60)");
      return {};
    }
    if (child->ValueStr() == "link") ScanLink(child);
    if (child->ValueStr() == "joint") ScanJoint(child);
  }
  std::map<std::string, int> link_index;
  for (size_t i = 0; i < links_.size(); ++i) {
    if (!link_index.emplace(links_[i].name, static_cast<int>(i)).second) {
      Error(links_[i].element, "duplicate link name " + Quoted(links_[i].name));
    }
  }
  std::set<std::string> joint_names;
  for (const JointInfo& joint : joints_) {
    if (!joint_names.insert(joint.name).second) {
      Error(joint.element, "duplicate joint name " + Quoted(joint.name));
    }
  }
  for (const JointInfo& joint : joints_) {
    for (auto [tag, name] : {std::pair<const char*, const std::string*>{"parent", &joint.parent},
                             std::pair<const char*, const std::string*>{"child", &joint.child}}) {
      if (!name->empty() && link_index.count(*name) == 0) {
        Error(joint.element->FirstChildElement(tag),
              "joint " + Quoted(joint.name) + ": unknown " + tag + " link " + Quoted(*name));
      }
    }
  }
  CheckTree(link_index);
  return link_index;
}

void UrdfReader::CheckTree(const std::map<std::string, int>& link_index) {
  // The parent joint of every link; a second parent is an error at the second <child>.
  std::vector<int> parent_joint(links_.size(), -1);
  for (size_t j = 0; j < joints_.size(); ++j) {
    const JointInfo& joint = joints_[j];
    const auto child = link_index.find(joint.child);
    if (child == link_index.end() || link_index.count(joint.parent) == 0) continue;
    int& parent = parent_joint[static_cast<size_t>(child->second)];
    if (parent >= 0) {
      const JointInfo& first = joints_[static_cast<size_t>(parent)];
      Error(joint.element->FirstChildElement("child"),
            "link " + Quoted(joint.child) + " has two parent joints: " + Quoted(first.name) +
                " (line " + std::to_string(first.element->Row()) + ") and " + Quoted(joint.name) +
                "; a URDF must be a tree");
      continue;
    }
    parent = static_cast<int>(j);
  }
  // Cycles of the parent relation (each link has one parent at most now): follow parents from
  // every link, marking the links of the current walk; meeting one again closes a cycle.
  enum : char { kUnseen, kOnWalk, kDone };
  std::vector<char> state(links_.size(), kUnseen);
  for (size_t start = 0; start < links_.size(); ++start) {
    std::vector<int> walk;
    int link = static_cast<int>(start);
    while (link >= 0 && state[static_cast<size_t>(link)] == kUnseen) {
      state[static_cast<size_t>(link)] = kOnWalk;
      walk.push_back(link);
      const int j = parent_joint[static_cast<size_t>(link)];
      link = j < 0 ? -1 : link_index.at(joints_[static_cast<size_t>(j)].parent);
    }
    if (link >= 0 && state[static_cast<size_t>(link)] == kOnWalk) {
      // The cycle is the walk from `link` on; cite its joint written first in the file.
      const auto from = std::find(walk.begin(), walk.end(), link);
      std::vector<int> cycle_joints;
      for (auto it = from; it != walk.end(); ++it)
        cycle_joints.push_back(parent_joint[static_cast<size_t>(*it)]);
      std::reverse(cycle_joints.begin(), cycle_joints.end());
      std::string path;
      for (int j : cycle_joints) {
        const JointInfo& joint = joints_[static_cast<size_t>(j)];
        path += (path.empty() ? "" : ", ") + Quoted(joint.name) + " (" + joint.parent + " -> " +
                joint.child + ")";
      }
      const int first = *std::min_element(cycle_joints.begin(), cycle_joints.end());
      Error(joints_[static_cast<size_t>(first)].element,
            "the joints form a cycle: " + path + "; a URDF must be a tree");
    }
    for (int l : walk) state[static_cast<size_t>(l)] = kDone;
  }
}

urdf::ModelInterfaceSharedPtr UrdfReader::ParseWithUrdfdom(const TiXmlDocument& document,
                                                           const SourceLocation& robot_where) {
  // urdfdom parses joints and the tree from a copy without the elements read by ScanRobot.
  TiXmlDocument stripped(document);
  for (TiXmlElement* link = stripped.RootElement()->FirstChildElement("link"); link != nullptr;
       link = link->NextSiblingElement("link")) {
    for (const char* tag : {"collision", "visual", "inertial"}) {
      while (TiXmlElement* child = link->FirstChildElement(tag)) link->RemoveChild(child);
    }
  }
  std::string stripped_text;
  stripped_text << stripped;
  urdf::ModelInterfaceSharedPtr urdf;
  CapturingOutputHandler handler;
  {
    std::lock_guard<std::mutex> lock(ConsoleBridgeMutex());
    console_bridge::useOutputHandler(&handler);
    urdf = urdf::parseURDF(stripped_text);
    console_bridge::restorePreviousOutputHandler();
  }
  for (const auto& [level, text] : handler.messages) {
    const SourceLocation where = CitedElement(text, robot_where);
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      builder_.Error(where, "urdfdom: " + text, &result_.diagnostics);
    } else {
      result_.diagnostics.Warning(where, "urdfdom: " + text, builder_.SourceLine(where));
    }
  }
  if (urdf == nullptr && !result_.diagnostics.has_errors()) {
    builder_.Error(robot_where, "urdfdom could not parse the robot", &result_.diagnostics);
  }
  return urdf;
}

SourceLocation UrdfReader::CitedElement(const std::string& text,
                                        const SourceLocation& robot_where) const {
  // urdfdom names the element in brackets ("joint [j2]"): cite it when we know it.
  SourceLocation where = robot_where;
  const size_t open = text.rfind('[');
  const size_t close = text.rfind(']');
  if (open == std::string::npos || close == std::string::npos || close <= open) return where;
  const std::string name = text.substr(open + 1, close - open - 1);
  for (const JointInfo& joint : joints_) {
    if (joint.name == name) where = At(joint.element);
  }
  if (where.line == robot_where.line && where.column == robot_where.column) {
    for (const LinkInfo& link : links_) {
      if (link.name == name) where = At(link.element);
    }
  }
  return where;
}

std::optional<Joint> UrdfReader::MakeJoint(const JointInfo& info, const urdf::ModelInterface& urdf,
                                           const std::map<std::string, int>& link_index) {
  const auto found = urdf.joints_.find(info.name);
  if (found == urdf.joints_.end() || found->second == nullptr) {
    Error(info.element, "joint " + Quoted(info.name) + " was not parsed by urdfdom");
    return std::nullopt;
  }
  const urdf::Joint& source = *found->second;
  Joint joint;
  joint.name = info.name;
  joint.where = At(info.element);
  joint.parent_link = link_index.at(info.parent);
  joint.child_link = link_index.at(info.child);
  switch (source.type) {
    case urdf::Joint::REVOLUTE:
      joint.type = JointType::kRevolute;
      break;
    case urdf::Joint::CONTINUOUS:
      joint.type = JointType::kContinuous;
      break;
    case urdf::Joint::PRISMATIC:
      joint.type = JointType::kPrismatic;
      break;
    case urdf::Joint::FIXED:
      joint.type = JointType::kFixed;
      break;
    default:
      Error(info.element, "joint " + Quoted(info.name) + " has an unsupported type");
      return std::nullopt;
  }
  const urdf::Pose& pose = source.parent_to_joint_origin_transform;
  joint.origin.setIdentity();
  joint.origin.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  joint.origin.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
          .normalized()
          .toRotationMatrix();
  joint.axis = Eigen::Vector3d(source.axis.x, source.axis.y, source.axis.z);
  const TiXmlElement* axis_element = info.element->FirstChildElement("axis");
  CheckAndNormaliseAxis(builder_, joint.name, joint.type, &joint.axis,
                        At(axis_element != nullptr ? axis_element : info.element),
                        &result_.diagnostics);
  const TiXmlElement* limit_element = info.element->FirstChildElement("limit");
  if (source.limits != nullptr && limit_element != nullptr && joint.type != JointType::kFixed) {
    JointLimits& limits = joint.limits;
    if (joint.type != JointType::kContinuous) {
      limits.lower = source.limits->lower;
      limits.upper = source.limits->upper;
      limits.has_position = true;
    }
    limits.velocity = source.limits->velocity;
    limits.effort = source.limits->effort;
    limits.has_velocity = true;
    limits.has_effort = true;
    CheckJointLimits(builder_, joint.name, joint.type, limits, At(limit_element),
                     &result_.diagnostics);
  }
  if (const TiXmlElement* safety = info.element->FirstChildElement("safety_controller");
      safety != nullptr && joint.type != JointType::kFixed) {
    JointLimits& limits = joint.limits;
    const std::string owner = "joint " + Quoted(joint.name);
    limits.has_safety_controller = true;
    limits.safety_where = At(safety);
    limits.has_soft_lower = safety->Attribute("soft_lower_limit") != nullptr;
    limits.has_soft_upper = safety->Attribute("soft_upper_limit") != nullptr;
    Numbers(safety, "soft_lower_limit", 1, false, owner, &limits.soft_lower);
    Numbers(safety, "soft_upper_limit", 1, false, owner, &limits.soft_upper);
    Numbers(safety, "k_position", 1, false, owner, &limits.k_position);
    Numbers(safety, "k_velocity", 1, true, owner, &limits.k_velocity);
  }
  return joint;
}

}  // namespace

LoadResult<RobotModel> RobotModel::FromUrdfString(const std::string& xml,
                                                  const std::string& file_name,
                                                  const ActiveJointSelection& selection,
                                                  const PackageSearch* packages) {
  const PackageSearch environment =
      packages == nullptr ? PackageSearch::FromEnvironment() : PackageSearch();
  UrdfReader reader(xml, file_name, selection, packages == nullptr ? environment : *packages);
  return reader.Read();
}

LoadResult<RobotModel> RobotModel::FromUrdfFile(const std::string& path,
                                                const ActiveJointSelection& selection,
                                                const PackageSearch* packages) {
  std::error_code error;
  // Refuse an oversized file before reading it (FromUrdfString checks the text it is given).
  if (const auto size = std::filesystem::file_size(path, error);
      !error && size > static_cast<std::uintmax_t>(kMaxUrdfBytes)) {
    LoadResult<RobotModel> result;
    result.diagnostics.Error({path, 1, 1}, TooLargeMessage(size));
    return result;
  }
  std::string why;
  const std::optional<std::string> text = ReadTextFile(path, &why);
  if (!text) {
    LoadResult<RobotModel> result;
    result.diagnostics.Error({path, 0, 0}, "cannot open URDF file: " + why);
    return result;
  }
  return FromUrdfString(*text, path, selection, packages);
}

}  // namespace ccert::model
