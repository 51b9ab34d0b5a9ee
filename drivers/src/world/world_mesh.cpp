#include "nbv/drivers/world/world_mesh.hpp"

#include <cmath>
#include <regex>

namespace nbv::drivers {

float luminance(const Eigen::Vector3f& rgb) {
    return 0.2126f * rgb.x() + 0.7152f * rgb.y() + 0.0722f * rgb.z();
}

std::optional<float> remission_from_material_name(const std::string& name) {
    static const std::regex pattern(R"(remission([0-9]*\.?[0-9]+))");
    std::smatch match;
    if (!std::regex_search(name, match, pattern)) return std::nullopt;
    const float value = std::stof(match[1].str());
    if (value < 0.0f || value > 1.0f) return std::nullopt;
    return value;
}

Eigen::Vector3f Material::color_at(const Eigen::Vector2f& uv) const {
    if (texture_bgr.empty()) return diffuse_rgb;
    const int w = texture_bgr.cols, h = texture_bgr.rows;
    // Bilinear with repetition; v = 0 is the image's bottom row, as in OBJ and assimp.
    const float x = (uv.x() - std::floor(uv.x())) * w - 0.5f;
    const float y = (1.0f - (uv.y() - std::floor(uv.y()))) * h - 0.5f;
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const float fx = x - x0, fy = y - y0;
    auto texel = [&](int xi, int yi) -> Eigen::Vector3f {
        const cv::Vec3b& p = texture_bgr.at<cv::Vec3b>(((yi % h) + h) % h, ((xi % w) + w) % w);
        return Eigen::Vector3f(p[2], p[1], p[0]) / 255.0f;
    };
    const Eigen::Vector3f top = texel(x0, y0) * (1 - fx) + texel(x0 + 1, y0) * fx;
    const Eigen::Vector3f bottom = texel(x0, y0 + 1) * (1 - fx) + texel(x0 + 1, y0 + 1) * fx;
    return diffuse_rgb.cwiseProduct(top * (1 - fy) + bottom * fy);
}

float Material::remission_at(const Eigen::Vector2f& uv) const {
    if (named_remission) return *named_remission;
    return luminance(color_at(uv));
}

Eigen::AlignedBox3f WorldMesh::bounds() const {
    Eigen::AlignedBox3f box;
    for (const auto& v : vertices) box.extend(v);
    return box;
}

Eigen::Vector2f WorldMesh::uv_at(std::uint32_t triangle, float u, float v) const {
    if (corner_uv.empty()) return Eigen::Vector2f::Zero();
    const auto& c = corner_uv[triangle];
    return (1.0f - u - v) * c[0] + u * c[1] + v * c[2];
}

void WorldMesh::add_quad(const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                         const Eigen::Vector3f& c, const Eigen::Vector3f& d,
                         std::uint32_t material, float uv_per_m) {
    const auto base = static_cast<std::uint32_t>(vertices.size());
    vertices.insert(vertices.end(), {a, b, c, d});
    const Eigen::Vector3f eu = (b - a).normalized();
    const Eigen::Vector3f ev = (d - a).normalized();
    auto uv = [&](const Eigen::Vector3f& p) {
        return Eigen::Vector2f((p - a).dot(eu) * uv_per_m, (p - a).dot(ev) * uv_per_m);
    };
    triangles.push_back({base, base + 1, base + 2});
    triangles.push_back({base, base + 2, base + 3});
    corner_uv.push_back({uv(a), uv(b), uv(c)});
    corner_uv.push_back({uv(a), uv(c), uv(d)});
    material_of_triangle.insert(material_of_triangle.end(), {material, material});
}

void WorldMesh::add_box(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi,
                        std::uint32_t material, float uv_per_m) {
    const float a = lo.x(), b = lo.y(), c = lo.z(), d = hi.x(), e = hi.y(), f = hi.z();
    auto quad = [&](Eigen::Vector3f p, Eigen::Vector3f q, Eigen::Vector3f r, Eigen::Vector3f s) {
        add_quad(p, q, r, s, material, uv_per_m);
    };
    quad({a, b, c}, {d, b, c}, {d, b, f}, {a, b, f});  // -y
    quad({d, e, c}, {a, e, c}, {a, e, f}, {d, e, f});  // +y
    quad({a, e, c}, {a, b, c}, {a, b, f}, {a, e, f});  // -x
    quad({d, b, c}, {d, e, c}, {d, e, f}, {d, b, f});  // +x
    quad({a, b, f}, {d, b, f}, {d, e, f}, {a, e, f});  // top
    quad({a, e, c}, {d, e, c}, {d, b, c}, {a, b, c});  // bottom
}

}  // namespace nbv::drivers
