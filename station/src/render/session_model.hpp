#pragma once
// A session's registered images as what is drawn and exported: the triangles in the map frame,
// textured from each image's camera picture where the picture shows them whole (camera_texture.hpp),
// remission grey or point colours elsewhere. Where several images' pictures show a surface, the
// one with the most pixels per metre there draws it: each cube of `texture_cell_m` holding a
// textured triangle's centroid is drawn by that image's triangles alone (textured and not), so
// that overlapping images neither fight in depth nor blur the picture. No I/O, no GL.
#include <memory>
#include <vector>

#include "nbv/drivers/io/session_files.hpp"
#include "nbv/engine/acquisition/camera_model.hpp"
#include "nbv/engine/robot_description.hpp"
#include "render/scene.hpp"

namespace nbv::station {

struct SessionModelOptions {
    bool points = false;            ///< the images as points instead of triangles (no textures)
    bool textures = true;           ///< the pictures on the triangles they show (false: vertex colours only)
    double cut_z_m = 0.0;           ///< leaves out what lies higher (a cutaway; 0: nothing left out)
    double cluster_cell_m = 0.0;    ///< merges the untextured triangles in cubes of this side (0: none)
    double texture_cell_m = 0.10;   ///< the cubes in which one image's picture draws a surface
};

struct SessionModel {
    ColoredMesh colored;                 ///< the triangles no picture draws, vertex-coloured
    PointSet points;                     ///< images without triangles, or every image with `points`
    std::vector<TexturedMesh> textured;  ///< one per image whose picture draws some triangles
};

/// `pictures[i]` is image i's camera picture (null or empty: none); it textures the image only
/// where it has the size of `robot.camera`.
SessionModel session_model(const std::vector<drivers::SessionImage>& images,
                           const std::vector<std::shared_ptr<const RgbImage>>& pictures, const RobotDescription& robot,
                           const SessionModelOptions& options = {});

}  // namespace nbv::station
