#pragma once
// Ray casting into a world mesh with Embree 3. One scene per world; thread-safe queries.
#include <Eigen/Core>
#include <memory>
#include <optional>

#include "nbv/drivers/world/world_mesh.hpp"

namespace nbv::drivers {

struct RayHit {
    float distance_m = 0.0f;
    std::uint32_t triangle = 0;
    float u = 0.0f, v = 0.0f;     ///< barycentric coordinates of the hit in its triangle
    Eigen::Vector3f normal;       ///< unit geometric normal, facing the ray's origin
};

class RayCaster {
public:
    explicit RayCaster(const WorldMesh& world);
    ~RayCaster();
    RayCaster(const RayCaster&) = delete;
    RayCaster& operator=(const RayCaster&) = delete;

    /// The first surface along origin + t * direction (unit) for t in (0, max_distance_m].
    std::optional<RayHit> cast(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction,
                               float max_distance_m) const;

    /// Surface color and remission at a hit (see world_mesh.hpp for the remission rule).
    Eigen::Vector3f color(const RayHit& hit) const;
    float remission(const RayHit& hit) const;

    const WorldMesh& world() const { return world_; }

private:
    struct Embree;
    const WorldMesh& world_;
    std::unique_ptr<Embree> embree_;
};

}  // namespace nbv::drivers
