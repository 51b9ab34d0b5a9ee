#include "nbv/drivers/io/session_files.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "parse_support.hpp"

namespace nbv::drivers {

std::string poses_json(const std::vector<SessionPose>& poses) {
    nlohmann::json scans = nlohmann::json::array();
    for (const SessionPose& p : poses) {
        nlohmann::json matrix = nlohmann::json::array();
        const Eigen::Matrix4d M = p.T_map_scan.matrix();
        for (int r = 0; r < 4; ++r) {
            for (int c = 0; c < 4; ++c) matrix.push_back(M(r, c));
        }
        nlohmann::json entry = {{"name", p.name}, {"T_map_scan", matrix}, {"registered", p.registered}};
        if (!p.failure.empty()) entry["failure"] = p.failure;
        scans.push_back(entry);
    }
    const nlohmann::json doc = {{"format", "nbv-session-poses"}, {"version", 1}, {"scans", scans}};
    return doc.dump(2) + "\n";
}

void write_poses_json(const std::filesystem::path& path, const std::vector<SessionPose>& poses) {
    write_file_atomically(path, poses_json(poses));
}

std::vector<SessionPose> read_poses_json(const std::filesystem::path& path) {
    const std::string text = parse::read_all(path);
    nlohmann::json doc;
    try {
        doc = nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
        // The byte offset, turned into a line number.
        const std::size_t at = std::min<std::size_t>(e.byte, text.size());
        const std::size_t line = 1 + std::count(text.begin(), text.begin() + at, '\n');
        throw parse::error_at(path, line, "not valid JSON");
    } catch (const nlohmann::json::exception& e) {  // a number beyond a double's range
        throw parse::error_at(path, 0, std::string("not valid JSON: ") + e.what());
    }
    const auto fail = [&](const std::string& what) { return parse::error_at(path, 0, what); };
    if (!doc.is_object() || !doc.contains("scans") || !doc["scans"].is_array()) {
        throw fail("expected an object with a \"scans\" array");
    }
    std::vector<SessionPose> poses;
    for (std::size_t i = 0; i < doc["scans"].size(); ++i) {
        const nlohmann::json& s = doc["scans"][i];
        const std::string where = "scans[" + std::to_string(i) + "]";
        if (!s.is_object() || !s.contains("name") || !s["name"].is_string()) {
            throw fail(where + ": no \"name\" string");
        }
        if (!s.contains("T_map_scan") || !s["T_map_scan"].is_array() || s["T_map_scan"].size() != 16) {
            throw fail(where + ": \"T_map_scan\" must be a list of 16 numbers");
        }
        Eigen::Matrix4d M;
        for (int k = 0; k < 16; ++k) {
            const nlohmann::json& v = s["T_map_scan"][k];
            if (!v.is_number() || !std::isfinite(v.get<double>())) {
                throw fail(where + ": \"T_map_scan\" entry " + std::to_string(k) + " is not a finite number");
            }
            M(k / 4, k % 4) = v.get<double>();
        }
        if (!M.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1), 1e-9)) {
            throw fail(where + ": the last row of \"T_map_scan\" must be 0 0 0 1");
        }
        const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
        if (!(R * R.transpose()).isApprox(Eigen::Matrix3d::Identity(), 1e-5) || R.determinant() < 0) {
            throw fail(where + ": the rotation of \"T_map_scan\" is not a rotation");
        }
        if (s.contains("registered") && !s["registered"].is_boolean()) throw fail(where + ": \"registered\" must be true or false");
        if (s.contains("failure") && !s["failure"].is_string()) throw fail(where + ": \"failure\" must be a string");
        SessionPose p;
        p.name = s["name"].get<std::string>();
        p.T_map_scan.matrix() = M;
        p.registered = s.value("registered", true);
        p.failure = s.value("failure", std::string());
        poses.push_back(p);
    }
    return poses;
}

std::vector<SessionImage> read_session_images(const std::filesystem::path& session) {
    const std::filesystem::path poses_file = session / "poses.json";
    if (!parse::something_at(poses_file)) throw FileError(poses_file.string() + ": missing (not a session?)");
    std::vector<SessionImage> out;
    for (SessionPose& pose : read_poses_json(poses_file)) {
        const std::filesystem::path image = session / "images" / (pose.name + ".ply");
        if (!parse::something_at(image)) throw FileError(image.string() + ": missing; poses.json names it");
        out.push_back({std::move(pose), read_ply(image)});
    }
    return out;
}

ScanMesh session_model_points(const std::vector<SessionImage>& images) {
    ScanMesh mesh;
    for (const SessionImage& image : images) {
        if (!in_model(image)) continue;
        const Eigen::Isometry3f T = image.pose.T_map_scan.cast<float>();
        const RecordedScan& s = image.scan;
        for (std::size_t i = 0; i < s.points.size(); ++i) {
            mesh.vertices.push_back(T * s.points[i]);
            mesh.normals.push_back(s.normals.empty() ? Eigen::Vector3f::Zero() : Eigen::Vector3f(T.linear() * s.normals[i]));
            mesh.remission.push_back(s.remission.empty() ? 0.5f : s.remission[i]);
            mesh.colors.push_back(s.colors.empty() ? Rgb8{128, 128, 128} : s.colors[i]);
        }
    }
    return mesh;
}

void write_surfels(const std::filesystem::path& path, const SurfelCloud& cloud) {
    ScanMesh mesh;
    mesh.vertices = cloud.points;
    mesh.normals = cloud.normals;
    mesh.remission = cloud.remission;
    for (const Eigen::Vector3f& c : cloud.color) {
        const Eigen::Vector3f v = (c * 255.0f).cwiseMax(0.0f).cwiseMin(255.0f);
        mesh.colors.push_back({static_cast<std::uint8_t>(v.x()), static_cast<std::uint8_t>(v.y()),
                               static_cast<std::uint8_t>(v.z())});
    }
    write_scan(path, mesh, Eigen::Isometry3d::Identity());
}

}  // namespace nbv::drivers
