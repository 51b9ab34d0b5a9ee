#include "nbv/drivers/sim/ray_caster.hpp"

#include <embree3/rtcore.h>

#include <limits>
#include <stdexcept>
#include <string>

namespace nbv::drivers {

struct RayCaster::Embree {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    ~Embree() {
        if (scene) rtcReleaseScene(scene);
        if (device) rtcReleaseDevice(device);
    }
};

RayCaster::RayCaster(const WorldMesh& world) : world_(world), embree_(std::make_unique<Embree>()) {
    embree_->device = rtcNewDevice(nullptr);
    if (!embree_->device) {
        throw std::runtime_error("Embree device cannot be created (error " +
                                 std::to_string(rtcGetDeviceError(nullptr)) + ")");
    }
    embree_->scene = rtcNewScene(embree_->device);
    rtcSetSceneBuildQuality(embree_->scene, RTC_BUILD_QUALITY_HIGH);
    RTCGeometry geometry = rtcNewGeometry(embree_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
        geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float),
        world.vertices.size()));
    for (std::size_t i = 0; i < world.vertices.size(); ++i) {
        for (int k = 0; k < 3; ++k) vertices[3 * i + k] = world.vertices[i][k];
    }
    auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
        world.triangles.size()));
    for (std::size_t i = 0; i < world.triangles.size(); ++i) {
        for (int k = 0; k < 3; ++k) indices[3 * i + k] = world.triangles[i][k];
    }
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(embree_->scene, geometry);
    rtcReleaseGeometry(geometry);
    rtcCommitScene(embree_->scene);
}

RayCaster::~RayCaster() = default;

std::optional<RayHit> RayCaster::cast(const Eigen::Vector3f& origin,
                                      const Eigen::Vector3f& direction,
                                      float max_distance_m) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit query{};
    query.ray.org_x = origin.x(), query.ray.org_y = origin.y(), query.ray.org_z = origin.z();
    query.ray.dir_x = direction.x(), query.ray.dir_y = direction.y(), query.ray.dir_z = direction.z();
    query.ray.tnear = 1e-4f;
    query.ray.tfar = max_distance_m;
    query.ray.mask = std::numeric_limits<unsigned>::max();
    query.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    query.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(embree_->scene, &context, &query);
    if (query.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
    RayHit hit;
    hit.distance_m = query.ray.tfar;
    hit.triangle = query.hit.primID;
    hit.u = query.hit.u, hit.v = query.hit.v;
    hit.normal = Eigen::Vector3f(query.hit.Ng_x, query.hit.Ng_y, query.hit.Ng_z).normalized();
    if (hit.normal.dot(direction) > 0.0f) hit.normal = -hit.normal;
    return hit;
}

Eigen::Vector3f RayCaster::color(const RayHit& hit) const {
    const Material& m = world_.materials[world_.material_of_triangle[hit.triangle]];
    return m.color_at(world_.uv_at(hit.triangle, hit.u, hit.v));
}

float RayCaster::remission(const RayHit& hit) const {
    const Material& m = world_.materials[world_.material_of_triangle[hit.triangle]];
    return m.remission_at(world_.uv_at(hit.triangle, hit.u, hit.v));
}

}  // namespace nbv::drivers
