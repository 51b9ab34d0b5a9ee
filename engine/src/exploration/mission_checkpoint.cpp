// A mission's checkpoint, and a mission resumed from one.
#include "nbv/engine/exploration/mission.hpp"

namespace nbv {

MissionCheckpoint Mission::checkpoint() const {
    MissionCheckpoint c;
    c.images = map_.records();
    c.constraints = map_.constraints();
    c.graph_edges = map_.graph_edges();
    c.driven = grid_.driven_segments();
    c.bumps = grid_.bumps();
    localizer_.save(c, base_.odometry());
    c.commanded = commanded_;
    c.log = log_;
    c.path_length_m = path_length_m_;
    c.image_path_m = image_path_m_;
    c.refused_motions = refused_motions_;
    c.executed = executed_;
    c.mission_time_s = base_.time_s();
    c.logged_rejections.assign(logged_rejections_.begin(), logged_rejections_.end());
    c.planner = planner_.checkpoint();
    return c;
}

Mission::Mission(DepthScanner& scanner, Camera& camera, MobileBase& base, RobotDescription robot,
                 ExplorationPlanner& planner, MissionParams params, const MissionCheckpoint& c,
                 std::vector<SurfelCloud> clouds)
    : Mission(scanner, camera, base, std::move(robot), planner, std::move(params)) {
    if (c.image_path_m.size() != c.images.size()) {
        throw std::invalid_argument("mission checkpoint: one path length per image is needed");
    }
    const int n = static_cast<int>(c.images.size());
    const auto check = [n](const std::vector<int>& indices, const char* what) {
        for (const int i : indices) {
            if (i < 0 || i >= n) {
                throw std::invalid_argument(std::string("mission checkpoint: ") + what + " names image " +
                                            std::to_string(i) + " of " + std::to_string(n));
            }
        }
    };
    for (const MappedScanRecord& r : c.images) check(r.model_images, "an image's model");
    for (const Space& s : c.planner.spaces) check(s.images, "a space");
    check(c.planner.ring_images, "the ring");
    map_.restore(c.images, std::move(clouds), c.constraints, c.graph_edges);
    grid_.restore(c.driven, c.bumps);
    grid_.update(map_);
    localizer_.restore(c, base_.odometry());
    commanded_ = c.commanded;
    log_ = c.log;
    path_length_m_ = c.path_length_m;
    image_path_m_ = c.image_path_m;
    refused_motions_ = c.refused_motions;
    executed_ = c.executed;
    logged_rejections_.insert(c.logged_rejections.begin(), c.logged_rejections.end());
    planner_.restore(c.planner);
    log(MissionEvent::Resumed, "resumed from the session's checkpoint: " + std::to_string(map_.size()) +
                                    " images, " + std::to_string(executed_) + " proposals executed");
}

}  // namespace nbv
