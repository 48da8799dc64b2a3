#include "platform_linux/camera/sensor_rig.hpp"

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "platform_linux/common/json_fields.hpp"

namespace kestrel::camera {
namespace {

using nlohmann::json;
namespace json_fields = platform::json_fields;
using json_fields::fail;

void only_fields(const json& object, const std::string& path,
                 std::initializer_list<const char*> allowed) {
    json_fields::check_known_fields(json_fields::object_at(object, path), path, allowed);
}

double number(const json& object, const std::string& path, const char* key, double fallback,
              double min, double max) {
    if (!object.contains(key)) return fallback;
    const json& v = object.at(key);
    const std::string field = json_fields::join(path, key);
    if (!v.is_number()) fail(field, "expected a number");
    const double x = v.get<double>();
    if (!std::isfinite(x) || x < min || x > max) {
        std::ostringstream range;
        range << "expected a number in [" << min << ", " << max << "]";
        fail(field, range.str());
    }
    return x;
}

int integer(const json& object, const std::string& path, const char* key, int fallback, int min,
            int max) {
    if (!object.contains(key)) return fallback;
    const json& v = object.at(key);
    if (!v.is_number_integer()) fail(path + "." + key, "expected an integer");
    const long long x = v.get<long long>();
    if (x < min || x > max) {
        fail(path + "." + key,
             "expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
    }
    return static_cast<int>(x);
}

std::string text(const json& object, const std::string& path, const char* key) {
    if (!object.contains(key)) fail(path + "." + key, "required");
    const json& v = object.at(key);
    if (!v.is_string() || v.get<std::string>().empty())
        fail(path + "." + key, "expected a non-empty string");
    return v.get<std::string>();
}

std::vector<double> numbers(const json& object, const std::string& path, const char* key,
                            std::size_t count, bool required) {
    const std::string field = path + "." + key;
    if (!object.contains(key)) {
        if (required) fail(field, "required");
        return std::vector<double>(count, 0.0);
    }
    const json& v = object.at(key);
    if (!v.is_array() || v.size() != count)
        fail(field, "expected an array of " + std::to_string(count) + " numbers");
    std::vector<double> out;
    for (const json& x : v) {
        if (!x.is_number() || !std::isfinite(x.get<double>()))
            fail(field, "expected finite numbers");
        out.push_back(x.get<double>());
    }
    return out;
}

map::PinholeIntrinsics intrinsics(const json& object, const std::string& path) {
    const std::vector<double> k = numbers(object, path, "intrinsics", 4, true);
    if (k[0] <= 0.0 || k[1] <= 0.0)
        fail(path + ".intrinsics", "expected [fx, fy, cx, cy], fx, fy > 0");
    return map::PinholeIntrinsics{k[0], k[1], k[2], k[3]};
}

CameraMount mount(const json& object, const std::string& path) {
    CameraMount m;
    const std::vector<double> p = numbers(object, path, "position_m", 3, false);
    m.position_m = Eigen::Vector3d(p[0], p[1], p[2]);
    m.yaw_deg = number(object, path, "yaw_deg", 0.0, -180.0, 180.0);
    m.pitch_down_deg = number(object, path, "pitch_down_deg", 0.0, -90.0, 90.0);
    m.roll_deg = number(object, path, "roll_deg", 0.0, -180.0, 180.0);
    return m;
}

PixelFormat pixel_format(const json& object, const std::string& path) {
    if (!object.contains("format")) return PixelFormat::kGrey;
    const json& v = object.at("format");
    if (v == "grey") return PixelFormat::kGrey;
    if (v == "yuyv") return PixelFormat::kYuyv;
    fail(path + ".format", "expected \"grey\" or \"yuyv\"");
}

void read_target_cameras(const json& section, SensorRig& rig) {
    const std::string path = "target_cameras";
    only_fields(
        section, path,
        {"tag_size_m", "target_tag_id", "decimation", "threads", "min_decision_margin", "cameras"});
    AprilTagConfig& d = rig.array.detector;
    d.tag_size_m = number(section, path, "tag_size_m", d.tag_size_m, 1e-3, 10.0);
    d.decimation = number(section, path, "decimation", d.decimation, 1.0, 8.0);
    d.threads = integer(section, path, "threads", d.threads, 1, 8);
    d.min_decision_margin =
        number(section, path, "min_decision_margin", d.min_decision_margin, 0.0, 255.0);
    rig.array.target_tag_id = integer(section, path, "target_tag_id", -1, -1, 586);
    if (!section.contains("cameras") || !section.at("cameras").is_array())
        fail(path + ".cameras", "expected an array of cameras");
    const json& list = section.at("cameras");
    if (list.size() > CameraArray::kMaxCameras)
        fail(path + ".cameras", "at most " + std::to_string(CameraArray::kMaxCameras) + " cameras");
    for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string at = path + ".cameras[" + std::to_string(i) + "]";
        const json& c = list[i];
        only_fields(c, at,
                    {"id", "device", "format", "width", "height", "fps", "intrinsics", "position_m",
                     "yaw_deg", "pitch_down_deg", "roll_deg"});
        RigCamera camera;
        camera.setup.id =
            static_cast<std::uint8_t>(integer(c, at, "id", static_cast<int>(i), 0, 255));
        for (const RigCamera& other : rig.cameras) {
            if (other.setup.id == camera.setup.id) fail(at + ".id", "duplicate camera id");
        }
        camera.setup.intrinsics = intrinsics(c, at);
        camera.setup.camera_to_body = optical_to_body(mount(c, at));
        camera.capture.device = text(c, at, "device");
        camera.capture.format = pixel_format(c, at);
        camera.capture.width = integer(c, at, "width", camera.capture.width, 16, 8192);
        camera.capture.height = integer(c, at, "height", camera.capture.height, 16, 8192);
        camera.capture.fps = integer(c, at, "fps", camera.capture.fps, 1, 500);
        rig.cameras.push_back(camera);
    }
}

void read_depth_camera(const json& section, SensorRig& rig) {
    const std::string path = "depth_camera";
    only_fields(section, path,
                {"device", "width", "height", "fps", "intrinsics", "position_m", "yaw_deg",
                 "pitch_down_deg", "roll_deg"});
    V4l2DepthConfig& d = rig.depth;
    d.device = text(section, path, "device");
    d.width = integer(section, path, "width", d.width, 16, 8192);
    d.height = integer(section, path, "height", d.height, 16, 8192);
    d.fps = integer(section, path, "fps", d.fps, 1, 500);
    d.intrinsics = intrinsics(section, path);
    d.camera_to_body = optical_to_body(mount(section, path));
    rig.has_depth = true;
}

}  // namespace

Eigen::Isometry3d optical_to_body(const CameraMount& mount) {
    const double deg = M_PI / 180.0;
    // Columns: the optical x (right), y (down), z (forward) axes in the mount's FLU frame.
    Eigen::Matrix3d mount_from_optical;
    mount_from_optical << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    const Eigen::Matrix3d body_from_mount =
        (Eigen::AngleAxisd(mount.yaw_deg * deg, Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(mount.pitch_down_deg * deg, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(mount.roll_deg * deg, Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
    out.linear() = body_from_mount * mount_from_optical;
    out.translation() = mount.position_m;
    return out;
}

const char* board_sensor_rig_path() { return KESTREL_BOARD_SENSORS; }

bool parse_sensor_rig(const std::string& content, const std::string& origin, SensorRig& rig,
                      std::string& error) {
    rig = SensorRig{};
    try {
        const json root = json::parse(content);
        only_fields(root, "", {"target_cameras", "depth_camera"});
        if (root.contains("target_cameras")) read_target_cameras(root.at("target_cameras"), rig);
        if (root.contains("depth_camera")) read_depth_camera(root.at("depth_camera"), rig);
    } catch (const json_fields::FieldError& e) {
        error = origin + ": " + e.what();
        return false;
    } catch (const json::exception& e) {
        error = origin + ": not valid JSON: " + e.what();
        return false;
    }
    return true;
}

bool load_sensor_rig(const std::string& path, SensorRig& rig, std::string& error) {
    std::ifstream in(path);
    if (!in) {
        error = path + ": cannot be read";
        return false;
    }
    std::ostringstream content;
    content << in.rdbuf();
    return parse_sensor_rig(content.str(), path, rig, error);
}

}  // namespace kestrel::camera
