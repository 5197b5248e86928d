#include "server/mcap/ros2_schemas.h"

#include <functional>
#include <map>
#include <set>
#include <stdexcept>
#include <vector>

namespace conav::mcap {
namespace {

struct Definition {
  const char* text;
  std::vector<const char*> depends;  ///< Direct dependencies.
};

// Jazzy's definitions of the types a ros2-profile recording writes, and of their fields.
const std::map<std::string_view, Definition>& definitions() {
  static const std::map<std::string_view, Definition> d = {
      {"builtin_interfaces/msg/Time", {"int32 sec\nuint32 nanosec\n", {}}},
      {"builtin_interfaces/msg/Duration", {"int32 sec\nuint32 nanosec\n", {}}},
      {"std_msgs/msg/Header",
       {"builtin_interfaces/Time stamp\nstring frame_id\n", {"builtin_interfaces/msg/Time"}}},
      {"std_msgs/msg/ColorRGBA", {"float32 r\nfloat32 g\nfloat32 b\nfloat32 a\n", {}}},
      {"geometry_msgs/msg/Vector3", {"float64 x\nfloat64 y\nfloat64 z\n", {}}},
      {"geometry_msgs/msg/Point", {"float64 x\nfloat64 y\nfloat64 z\n", {}}},
      {"geometry_msgs/msg/Quaternion",
       {"float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n", {}}},
      {"geometry_msgs/msg/Pose",
       {"Point position\nQuaternion orientation\n",
        {"geometry_msgs/msg/Point", "geometry_msgs/msg/Quaternion"}}},
      {"geometry_msgs/msg/PoseStamped",
       {"std_msgs/Header header\nPose pose\n", {"std_msgs/msg/Header", "geometry_msgs/msg/Pose"}}},
      {"geometry_msgs/msg/PoseWithCovariance",
       {"Pose pose\nfloat64[36] covariance\n", {"geometry_msgs/msg/Pose"}}},
      {"geometry_msgs/msg/Twist",
       {"Vector3  linear\nVector3  angular\n", {"geometry_msgs/msg/Vector3"}}},
      {"geometry_msgs/msg/TwistStamped",
       {"std_msgs/Header header\nTwist twist\n",
        {"std_msgs/msg/Header", "geometry_msgs/msg/Twist"}}},
      {"geometry_msgs/msg/TwistWithCovariance",
       {"Twist twist\nfloat64[36] covariance\n", {"geometry_msgs/msg/Twist"}}},
      {"geometry_msgs/msg/Wrench",
       {"Vector3  force\nVector3  torque\n", {"geometry_msgs/msg/Vector3"}}},
      {"geometry_msgs/msg/WrenchStamped",
       {"std_msgs/Header header\nWrench wrench\n",
        {"std_msgs/msg/Header", "geometry_msgs/msg/Wrench"}}},
      {"geometry_msgs/msg/Transform",
       {"Vector3 translation\nQuaternion rotation\n",
        {"geometry_msgs/msg/Vector3", "geometry_msgs/msg/Quaternion"}}},
      {"geometry_msgs/msg/TransformStamped",
       {"std_msgs/Header header\nstring child_frame_id\nTransform transform\n",
        {"std_msgs/msg/Header", "geometry_msgs/msg/Transform"}}},
      {"tf2_msgs/msg/TFMessage",
       {"geometry_msgs/TransformStamped[] transforms\n", {"geometry_msgs/msg/TransformStamped"}}},
      {"nav_msgs/msg/Odometry",
       {"std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\n"
        "geometry_msgs/TwistWithCovariance twist\n",
        {"std_msgs/msg/Header", "geometry_msgs/msg/PoseWithCovariance",
         "geometry_msgs/msg/TwistWithCovariance"}}},
      {"nav_msgs/msg/Path",
       {"std_msgs/Header header\ngeometry_msgs/PoseStamped[] poses\n",
        {"std_msgs/msg/Header", "geometry_msgs/msg/PoseStamped"}}},
      {"nav_msgs/msg/MapMetaData",
       {"builtin_interfaces/Time map_load_time\nfloat32 resolution\nuint32 width\nuint32 height\n"
        "geometry_msgs/Pose origin\n",
        {"builtin_interfaces/msg/Time", "geometry_msgs/msg/Pose"}}},
      {"nav_msgs/msg/OccupancyGrid",
       {"std_msgs/Header header\nMapMetaData info\nint8[] data\n",
        {"std_msgs/msg/Header", "nav_msgs/msg/MapMetaData"}}},
      {"sensor_msgs/msg/LaserScan",
       {"std_msgs/Header header\nfloat32 angle_min\nfloat32 angle_max\nfloat32 angle_increment\n"
        "float32 time_increment\nfloat32 scan_time\nfloat32 range_min\nfloat32 range_max\n"
        "float32[] ranges\nfloat32[] intensities\n",
        {"std_msgs/msg/Header"}}},
      {"sensor_msgs/msg/CompressedImage",
       {"std_msgs/Header header\nstring format\nuint8[] data\n", {"std_msgs/msg/Header"}}},
      {"visualization_msgs/msg/UVCoordinate", {"float32 u\nfloat32 v\n", {}}},
      {"visualization_msgs/msg/MeshFile", {"string filename\nuint8[] data\n", {}}},
      {"visualization_msgs/msg/Marker",
       {"int32 ARROW=0\nint32 CUBE=1\nint32 SPHERE=2\nint32 CYLINDER=3\nint32 LINE_STRIP=4\n"
        "int32 LINE_LIST=5\nint32 CUBE_LIST=6\nint32 SPHERE_LIST=7\nint32 POINTS=8\n"
        "int32 TEXT_VIEW_FACING=9\nint32 MESH_RESOURCE=10\nint32 TRIANGLE_LIST=11\n"
        "int32 ARROW_STRIP=12\nint32 ADD=0\nint32 MODIFY=0\nint32 DELETE=2\nint32 DELETEALL=3\n"
        "std_msgs/Header header\nstring ns\nint32 id\nint32 type\nint32 action\n"
        "geometry_msgs/Pose pose\ngeometry_msgs/Vector3 scale\nstd_msgs/ColorRGBA color\n"
        "builtin_interfaces/Duration lifetime\nbool frame_locked\ngeometry_msgs/Point[] points\n"
        "std_msgs/ColorRGBA[] colors\nstring texture_resource\n"
        "sensor_msgs/CompressedImage texture\nUVCoordinate[] uv_coordinates\nstring text\n"
        "string mesh_resource\nMeshFile mesh_file\nbool mesh_use_embedded_materials\n",
        {"std_msgs/msg/Header", "geometry_msgs/msg/Pose", "geometry_msgs/msg/Vector3",
         "std_msgs/msg/ColorRGBA", "builtin_interfaces/msg/Duration", "geometry_msgs/msg/Point",
         "sensor_msgs/msg/CompressedImage", "visualization_msgs/msg/UVCoordinate",
         "visualization_msgs/msg/MeshFile"}}},
      {"visualization_msgs/msg/MarkerArray",
       {"Marker[] markers\n", {"visualization_msgs/msg/Marker"}}},
  };
  return d;
}

const Definition& find(std::string_view type) {
  const auto it = definitions().find(type);
  if (it == definitions().end()) {
    throw std::invalid_argument("no ros2msg definition for " + std::string(type));
  }
  return it->second;
}

}  // namespace

std::string ros2msg_definition(std::string_view type) {
  // As rosbag2 writes it: each definition's dependencies once, in sorted order, named as
  // its fields name them (pkg/Name, without msg/).
  const auto short_name = [](std::string_view t) {
    std::string s(t);
    if (const auto at = s.find("/msg/"); at != std::string::npos) s.erase(at, 4);
    return s;
  };
  std::set<std::string_view> seen{type};
  std::function<std::string(std::string_view)> text = [&](std::string_view t) {
    const Definition& d = find(t);
    std::map<std::string, std::string_view> depends;  // By the name written, sorted.
    for (const std::string_view dep : d.depends) depends.emplace(short_name(dep), dep);
    std::string out = d.text;
    for (const auto& [name, dep] : depends) {
      if (!seen.insert(dep).second) continue;
      out += "\n" + std::string(80, '=') + "\nMSG: " + name + "\n" + text(dep);
    }
    return out;
  };
  return text(type);
}

}  // namespace conav::mcap
