#include "render/session_model.hpp"

#include <algorithm>
#include <optional>
#include <unordered_map>

#include "nbv/engine/acquisition/camera_texture.hpp"

namespace nbv::station {
namespace {

Eigen::Vector3f rgb(const Rgb8& c) { return Eigen::Vector3f(c[0], c[1], c[2]) / 255.0f; }

// One image in the map frame, with its picture's coordinates where it has a usable picture.
struct PlacedImage {
    const drivers::RecordedScan* scan = nullptr;
    Eigen::Isometry3f T_camera_map = Eigen::Isometry3f::Identity();
    std::vector<Eigen::Vector3f> positions;
    std::optional<CameraTexture> texture;
    std::shared_ptr<const RgbImage> picture;
};

bool fits(const std::shared_ptr<const RgbImage>& picture, const PinholeCamera& camera) {
    return picture && !picture->empty() && picture->width == camera.width_px && picture->height == camera.height_px;
}

CameraTexture texture_of(const drivers::RecordedScan& scan, const RobotDescription& robot) {
    ScanMesh mesh;
    mesh.vertices = scan.points;
    mesh.triangles.reserve(scan.triangles.size());
    for (const Eigen::Vector3i& t : scan.triangles) {
        mesh.triangles.push_back({static_cast<std::uint32_t>(t.x()), static_cast<std::uint32_t>(t.y()), static_cast<std::uint32_t>(t.z())});
    }
    return camera_texture(mesh, robot.camera, robot.T_scanner_camera);
}

struct CellOwner {
    float density_px_per_m = 0.0f;
    int image = -1;
};

class ModelBuilder {
public:
    ModelBuilder(std::vector<PlacedImage> images, const PinholeCamera& camera, const SessionModelOptions& options)
        : images_(std::move(images)), camera_(camera), options_(options), inv_cell_(1.0 / options.texture_cell_m) {}

    SessionModel build() {
        SessionModel model;
        model.points.size_px = 2.0f;
        claim_cells();
        for (std::size_t i = 0; i < images_.size(); ++i) add_image(static_cast<int>(i), model);
        if (options_.cluster_cell_m > 0) cluster(model);
        return model;
    }

private:
    // Every mesh through the same clusters (of all the images' vertices), so that the textured
    // triangles meet the coloured ones without gaps; a textured cluster's picture coordinates are
    // its projection into the picture.
    void cluster(SessionModel& model) const {
        const VertexClusters clusters = vertex_clusters(model.colored.positions, model.colored.colors, options_.cluster_cell_m);
        model.colored = clustered(model.colored, clusters);
        for (std::size_t k = 0; k < model.textured.size(); ++k) {
            const Eigen::Isometry3f& T = images_[static_cast<std::size_t>(textured_image_[k])].T_camera_map;
            model.textured[k] = clustered(model.textured[k], clusters, [&](const Eigen::Vector3f& p) {
                Eigen::Vector3f c = T * p;
                c.z() = std::max(c.z(), 1e-6f);
                return picture_uv(camera_, c);
            });
        }
    }

    Eigen::Vector3f corner(const PlacedImage& image, const Eigen::Vector3i& t, int k) const { return image.positions[t[k]]; }
    bool cut(const PlacedImage& image, const Eigen::Vector3i& t) const {
        const float z = static_cast<float>(options_.cut_z_m);
        return z > 0 && (corner(image, t, 0).z() > z || corner(image, t, 1).z() > z || corner(image, t, 2).z() > z);
    }
    std::uint64_t cell_of(const PlacedImage& image, const Eigen::Vector3i& t) const {
        return cube_key((corner(image, t, 0) + corner(image, t, 1) + corner(image, t, 2)) / 3.0f, inv_cell_);
    }

    // Each cube goes to the image whose picture has the most pixels per metre in it.
    void claim_cells() {
        for (std::size_t i = 0; i < images_.size(); ++i) {
            const PlacedImage& image = images_[i];
            if (!image.texture) continue;
            for (std::size_t t = 0; t < image.scan->triangles.size(); ++t) {
                const Eigen::Vector3i& tri = image.scan->triangles[t];
                const float density = image.texture->density_px_per_m[t];
                if (density <= 0.0f || cut(image, tri)) continue;
                CellOwner& owner = owners_[cell_of(image, tri)];
                if (density > owner.density_px_per_m) owner = {density, static_cast<int>(i)};
            }
        }
    }

    void add_image(int index, SessionModel& model) {
        const PlacedImage& image = images_[static_cast<std::size_t>(index)];
        const drivers::RecordedScan& scan = *image.scan;
        const bool has_colors = scan.colors.size() == scan.points.size();
        const bool has_remission = scan.remission.size() == scan.points.size();
        const auto color = [&](std::size_t v) -> Eigen::Vector3f {
            return has_colors ? rgb(scan.colors[v]) : has_remission ? Eigen::Vector3f::Constant(scan.remission[v]) : Eigen::Vector3f::Constant(0.7f);
        };
        if (options_.points || scan.triangles.empty()) {
            for (std::size_t v = 0; v < scan.points.size(); ++v) {
                if (options_.cut_z_m > 0 && image.positions[v].z() > options_.cut_z_m) continue;
                model.points.positions.push_back(image.positions[v]), model.points.colors.push_back(color(v));
            }
            return;
        }
        ColoredMesh& colored = model.colored;
        const auto base = static_cast<std::uint32_t>(colored.positions.size());
        for (std::size_t v = 0; v < scan.points.size(); ++v) colored.positions.push_back(image.positions[v]), colored.colors.push_back(color(v));
        TexturedMesh textured;
        std::vector<std::int32_t> textured_index(image.texture ? scan.points.size() : 0, -1);
        for (std::size_t t = 0; t < scan.triangles.size(); ++t) {
            const Eigen::Vector3i& tri = scan.triangles[t];
            if (cut(image, tri)) continue;
            if (!owners_.empty()) {
                const auto owner = owners_.find(cell_of(image, tri));
                if (owner != owners_.end() && owner->second.image != index) continue;  // another picture draws it
            }
            if (image.texture && image.texture->textured(t)) {
                for (int k = 0; k < 3; ++k) {
                    std::int32_t& at = textured_index[static_cast<std::size_t>(tri[k])];
                    if (at < 0) {
                        at = static_cast<std::int32_t>(textured.positions.size());
                        textured.positions.push_back(image.positions[tri[k]]);
                        textured.uvs.push_back(image.texture->uv[tri[k]]);
                    }
                    textured.indices.push_back(static_cast<std::uint32_t>(at));
                }
                continue;
            }
            colored.indices.insert(colored.indices.end(), {base + static_cast<std::uint32_t>(tri.x()), base + static_cast<std::uint32_t>(tri.y()),
                                                           base + static_cast<std::uint32_t>(tri.z())});
        }
        if (textured.indices.empty()) return;
        textured.texture = image.picture;
        textured.name = scan.name;
        model.textured.push_back(std::move(textured));
        textured_image_.push_back(index);
    }

    std::vector<PlacedImage> images_;
    PinholeCamera camera_;
    SessionModelOptions options_;
    std::vector<int> textured_image_;  ///< the image of each textured mesh
    double inv_cell_;
    std::unordered_map<std::uint64_t, CellOwner> owners_;
};

}  // namespace

SessionModel session_model(const std::vector<drivers::SessionImage>& images,
                           const std::vector<std::shared_ptr<const RgbImage>>& pictures, const RobotDescription& robot,
                           const SessionModelOptions& options) {
    std::vector<PlacedImage> placed;
    for (std::size_t i = 0; i < images.size(); ++i) {
        // An image whose registration failed is not in the model (its pose is a guess).
        if (!drivers::in_model(images[i])) continue;
        PlacedImage p;
        p.scan = &images[i].scan;
        const Eigen::Isometry3f T = images[i].pose.T_map_scan.cast<float>();
        p.positions.reserve(p.scan->points.size());
        for (const Eigen::Vector3f& v : p.scan->points) p.positions.push_back(T * v);
        const std::shared_ptr<const RgbImage> picture = i < pictures.size() ? pictures[i] : nullptr;
        if (options.textures && !options.points && !p.scan->triangles.empty() && fits(picture, robot.camera)) {
            p.texture = texture_of(*p.scan, robot);
            p.picture = picture;
            p.T_camera_map = (images[i].pose.T_map_scan * robot.T_scanner_camera).inverse().cast<float>();
        }
        placed.push_back(std::move(p));
    }
    return ModelBuilder(std::move(placed), robot.camera, options).build();
}

}  // namespace nbv::station
