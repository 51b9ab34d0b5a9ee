#pragma once
// The next-view rating of a session as the operator sees it: the attributed grid rebuilt from
// the session's registered images, every candidate cell's G (paper III.B, the ExploreRoom
// weights), its best orientation, and the view the planner would choose next from the robot's
// last pose (with its path), or why there is none.
#include <optional>
#include <string>

#include "nbv/engine/exploration/proposal.hpp"
#include "nbv/engine/planning/view_rating.hpp"
#include "render/scene.hpp"
#include "render/session_scene.hpp"

namespace nbv::station {

struct SessionRatings {
    AttributedGrid grid;
    ViewRatings ratings;
    std::optional<Proposal> next_view;
    std::string why_none;  ///< when there is no next view
};

SessionRatings rate_session(const SessionContents& session, const SessionSceneOptions& options = {});

/// A color ramp for ratings in [0, 1]: dark blue, green, yellow, red.
Eigen::Vector3f heat_color(double t);

/// The heat map as quads 3 cm above the floor, arrows for the best orientations every
/// `arrow_every_m`, and the next view (a large cyan arrow and its path).
void add_rating_overlay(Scene& scene, const SessionRatings& r, double floor_z_m, double arrow_every_m = 0.5);

}  // namespace nbv::station
