#pragma once
// Off-screen OpenGL rendering without a display server: EGL on Mesa's surfaceless platform
// (llvmpipe on the CPU) or on an EGL device (a GPU), an OpenGL 3.3 core context drawing into a
// framebuffer object, read back into an OpenCV image. All GL code of the station is here.
#include <memory>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>

#include "render/scene.hpp"

namespace nbv::station {

/// No EGL or no OpenGL 3.3 here: the message says what is missing and how to get it.
class RenderError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

class OffscreenRenderer {
public:
    /// Throws RenderError when no EGL display or context can be made, or the size is bad.
    OffscreenRenderer(int width_px, int height_px);
    ~OffscreenRenderer();
    OffscreenRenderer(const OffscreenRenderer&) = delete;
    OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

    /// Uploads the scene's buffers (once; frames after reuse them).
    void set_scene(const Scene& scene);
    /// One frame of the scene set last, as an 8-bit BGR image.
    cv::Mat render(const Camera& camera);

    int width() const;
    int height() const;
    /// The GL renderer's name (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)") and the EGL platform.
    std::string description() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace nbv::station
