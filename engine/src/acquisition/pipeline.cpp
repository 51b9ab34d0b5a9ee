#include "nbv/engine/acquisition/pipeline.hpp"

namespace nbv {

ProcessedScan process_depth_image(DepthImage image, const RgbImage& camera_image,
                                  const RobotDescription& robot, const AcquisitionParams& params) {
    ProcessedScan scan;
    scan.unreflected_beams = image.count(PointStatus::NoReturn);
    scan.invalid = mark_invalid_points(image, robot, params.invalid);
    const PointGrid filtered = mean_filter(PointGrid::from_image(image), params.filter);
    scan.mesh = triangulate(filtered, params.triangulation);
    scan.mesh.remission.resize(scan.mesh.size());
    for (std::size_t v = 0; v < scan.mesh.size(); ++v) {
        scan.mesh.remission[v] = image.remission[scan.mesh.cell[v]];
    }
    colorize(scan.mesh, camera_image, robot.camera, robot.T_scanner_camera, params.color);
    scan.image = std::move(image);
    return scan;
}

}  // namespace nbv
