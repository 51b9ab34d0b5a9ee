#include "render/gl_renderer.hpp"

#define EGL_EGLEXT_PROTOTYPES
#include <EGL/egl.h>
#include <EGL/eglext.h>
#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>

#include <cstdlib>
#include <cstring>
#include <map>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace nbv::station {
namespace {

const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 color;
layout(location = 2) in vec2 uv;
uniform mat4 view_projection;
uniform float point_size;
out vec3 v_color;
out vec3 v_world;
out vec2 v_uv;
void main() {
    v_color = color;
    v_uv = uv;
    v_world = position;
    gl_Position = view_projection * vec4(position, 1.0);
    gl_PointSize = point_size;
}
)";

// Meshes are lit by the camera (a headlight) from their screen-space normal; lines and points
// keep their color. A textured mesh takes its color from its picture, unlit: the picture has the
// light it was taken in.
const char* kFragmentShader = R"(#version 330 core
in vec3 v_color;
in vec3 v_world;
in vec2 v_uv;
uniform int lit;
uniform int textured;
uniform sampler2D picture;
uniform vec3 eye;
out vec4 frag;
void main() {
    vec3 c = textured == 1 ? texture(picture, v_uv).rgb : v_color;
    if (lit == 1) {
        vec3 n = normalize(cross(dFdx(v_world), dFdy(v_world)));
        vec3 to_eye = normalize(eye - v_world);
        float shade = 0.45 + 0.55 * abs(dot(n, to_eye));
        c *= shade;
    }
    frag = vec4(c, 1.0);
}
)";

struct Batch {
    GLuint vao = 0, vbo = 0, ebo = 0;
    GLsizei count = 0;
    GLenum mode = GL_TRIANGLES;
    bool indexed = false;
    float point_size = 1.0f;
    GLuint texture = 0;  ///< a textured mesh's picture (owned by Impl::textures)
};

GLuint compile(GLenum type, const char* source) {
    const GLuint s = glCreateShader(type);
    glShaderSource(s, 1, &source, nullptr);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[2048];
        glGetShaderInfoLog(s, sizeof log, nullptr, log);
        throw RenderError(std::string("render: shader does not compile: ") + log);
    }
    return s;
}

const char* kHowToFix =
    " (off-screen rendering needs Mesa's EGL and llvmpipe: apt-get install libegl-mesa0 "
    "libgl1-mesa-dri; on a GPU machine its vendor's EGL)";

}  // namespace

struct OffscreenRenderer::Impl {
    EGLDisplay display = EGL_NO_DISPLAY;
    EGLContext context = EGL_NO_CONTEXT;
    std::string platform;
    int width = 0, height = 0;
    GLuint fbo = 0, color_rb = 0, depth_rb = 0, program = 0;
    std::vector<Batch> batches;
    std::map<const RgbImage*, GLuint> textures;  ///< each picture uploaded once
    Eigen::Vector3f background{0, 0, 0};

    EGLDisplay open_display() {
        // A hardware EGL device where there is one (unless software rendering is forced, as
        // the snapshot tests do); else Mesa's surfaceless platform.
        const char* software = std::getenv("LIBGL_ALWAYS_SOFTWARE");
        const bool force_software = software && std::strcmp(software, "0") != 0;
        const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
        const std::string extensions = client ? client : "";
        if (!force_software && extensions.find("EGL_EXT_platform_device") != std::string::npos) {
            auto query_devices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
            auto device_string = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(eglGetProcAddress("eglQueryDeviceStringEXT"));
            EGLDeviceEXT devices[8];
            EGLint n = 0;
            if (query_devices && device_string && query_devices(8, devices, &n)) {
                for (EGLint i = 0; i < n; ++i) {
                    const char* ext = device_string(devices[i], EGL_EXTENSIONS);
                    if (ext && std::strstr(ext, "EGL_MESA_device_software")) continue;
                    EGLDisplay d = eglGetPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
                    if (d != EGL_NO_DISPLAY && eglInitialize(d, nullptr, nullptr)) {
                        platform = "EGL device";
                        return d;
                    }
                }
            }
        }
        if (extensions.find("EGL_MESA_platform_surfaceless") == std::string::npos) {
            throw RenderError(std::string("render: this EGL has no surfaceless platform") + kHowToFix);
        }
        EGLDisplay d = eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        if (d == EGL_NO_DISPLAY || !eglInitialize(d, nullptr, nullptr)) {
            throw RenderError(std::string("render: no EGL display") + kHowToFix);
        }
        platform = "Mesa surfaceless";
        return d;
    }

    void init(int w, int h) {
        if (w < 16 || h < 16 || w > 8192 || h > 8192) {
            throw RenderError("render: the size " + std::to_string(w) + "x" + std::to_string(h) +
                              " is outside 16x16 .. 8192x8192");
        }
        width = w, height = h;
        display = open_display();
        if (!eglBindAPI(EGL_OPENGL_API)) throw RenderError(std::string("render: EGL has no OpenGL") + kHowToFix);
        const EGLint config_attributes[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                            EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8,
                                            EGL_DEPTH_SIZE, 24, EGL_NONE};
        EGLConfig config;
        EGLint configs = 0;
        if (!eglChooseConfig(display, config_attributes, &config, 1, &configs) || configs < 1) {
            throw RenderError(std::string("render: no EGL config for OpenGL") + kHowToFix);
        }
        const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                                             EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                             EGL_NONE};
        context = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attributes);
        if (context == EGL_NO_CONTEXT) throw RenderError(std::string("render: no OpenGL 3.3 core context") + kHowToFix);
        if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
            throw RenderError("render: eglMakeCurrent without a surface failed");
        }
        glGenFramebuffers(1, &fbo);
        glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        glGenRenderbuffers(1, &color_rb);
        glBindRenderbuffer(GL_RENDERBUFFER, color_rb);
        glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_rb);
        glGenRenderbuffers(1, &depth_rb);
        glBindRenderbuffer(GL_RENDERBUFFER, depth_rb);
        glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb);
        if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
            throw RenderError("render: the framebuffer object is incomplete");
        }
        program = glCreateProgram();
        const GLuint vs = compile(GL_VERTEX_SHADER, kVertexShader), fs = compile(GL_FRAGMENT_SHADER, kFragmentShader);
        glAttachShader(program, vs);
        glAttachShader(program, fs);
        glLinkProgram(program);
        glDeleteShader(vs);
        glDeleteShader(fs);
        GLint ok = 0;
        glGetProgramiv(program, GL_LINK_STATUS, &ok);
        if (!ok) throw RenderError("render: the shader program does not link");
        glEnable(GL_PROGRAM_POINT_SIZE);
    }

    void clear_batches() {
        for (Batch& b : batches) {
            glDeleteBuffers(1, &b.vbo);
            if (b.ebo) glDeleteBuffers(1, &b.ebo);
            glDeleteVertexArrays(1, &b.vao);
        }
        batches.clear();
        for (const auto& [picture, texture] : textures) glDeleteTextures(1, &texture);
        textures.clear();
    }

    GLuint upload(const RgbImage& picture) {
        if (const auto known = textures.find(&picture); known != textures.end()) return known->second;
        GLuint texture = 0;
        glGenTextures(1, &texture);
        glBindTexture(GL_TEXTURE_2D, texture);
        glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, picture.width, picture.height, 0, GL_RGB, GL_UNSIGNED_BYTE, picture.rgb.data());
        glGenerateMipmap(GL_TEXTURE_2D);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        glBindTexture(GL_TEXTURE_2D, 0);
        textures.emplace(&picture, texture);
        return texture;
    }

    // A batch of `vertices` vertices interleaved as position (attribute 0, 3 floats) and then
    // `second` (2: its colour, 3 floats; or 2: its picture coordinates, 2 floats), drawn by
    // `indices` where given, else in order.
    void add_interleaved(Batch b, const std::vector<float>& interleaved, std::size_t vertices, GLuint second, GLint second_size,
                         const std::vector<std::uint32_t>* indices) {
        const GLsizei stride = static_cast<GLsizei>((3 + second_size) * sizeof(float));
        glGenVertexArrays(1, &b.vao);
        glBindVertexArray(b.vao);
        glGenBuffers(1, &b.vbo);
        glBindBuffer(GL_ARRAY_BUFFER, b.vbo);
        glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(interleaved.size() * sizeof(float)), interleaved.data(), GL_STATIC_DRAW);
        glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, nullptr);
        glEnableVertexAttribArray(0);
        glVertexAttribPointer(second, second_size, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(3 * sizeof(float)));
        glEnableVertexAttribArray(second);
        if (indices) {
            glGenBuffers(1, &b.ebo);
            glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, b.ebo);
            glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices->size() * sizeof(std::uint32_t)),
                         indices->data(), GL_STATIC_DRAW);
            b.indexed = true;
            b.count = static_cast<GLsizei>(indices->size());
        } else {
            b.count = static_cast<GLsizei>(vertices);
        }
        glBindVertexArray(0);
        batches.push_back(b);
    }

    void add_textured(const TexturedMesh& m) {
        if (m.positions.empty() || m.uvs.size() != m.positions.size() || !m.texture || m.texture->empty()) return;
        Batch b;
        b.texture = upload(*m.texture);
        std::vector<float> interleaved;
        interleaved.reserve(m.positions.size() * 5);
        for (std::size_t i = 0; i < m.positions.size(); ++i) {
            interleaved.insert(interleaved.end(), {m.positions[i].x(), m.positions[i].y(), m.positions[i].z(), m.uvs[i].x(), m.uvs[i].y()});
        }
        add_interleaved(b, interleaved, m.positions.size(), 2, 2, &m.indices);
    }

    void add_batch(const std::vector<Eigen::Vector3f>& positions, const std::vector<Eigen::Vector3f>& colors,
                   const std::vector<std::uint32_t>* indices, GLenum mode, float point_size) {
        if (positions.empty() || colors.size() != positions.size()) return;
        Batch b;
        b.mode = mode, b.point_size = point_size;
        std::vector<float> interleaved;
        interleaved.reserve(positions.size() * 6);
        for (std::size_t i = 0; i < positions.size(); ++i) {
            interleaved.insert(interleaved.end(), {positions[i].x(), positions[i].y(), positions[i].z(),
                                                   colors[i].x(), colors[i].y(), colors[i].z()});
        }
        add_interleaved(b, interleaved, positions.size(), 1, 3, indices);
    }

    ~Impl() {
        if (display == EGL_NO_DISPLAY) return;
        if (context != EGL_NO_CONTEXT) {
            eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context);
            clear_batches();
            if (program) glDeleteProgram(program);
            if (fbo) glDeleteFramebuffers(1, &fbo);
            if (color_rb) glDeleteRenderbuffers(1, &color_rb);
            if (depth_rb) glDeleteRenderbuffers(1, &depth_rb);
            eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
            eglDestroyContext(display, context);
        }
        eglTerminate(display);
    }
};

OffscreenRenderer::OffscreenRenderer(int width_px, int height_px) : impl_(std::make_unique<Impl>()) {
    impl_->init(width_px, height_px);
}

OffscreenRenderer::~OffscreenRenderer() = default;

int OffscreenRenderer::width() const { return impl_->width; }
int OffscreenRenderer::height() const { return impl_->height; }

std::string OffscreenRenderer::description() const {
    const auto* name = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    return std::string(name ? name : "unknown renderer") + " via " + impl_->platform;
}

void OffscreenRenderer::set_scene(const Scene& scene) {
    eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, impl_->context);
    impl_->clear_batches();
    impl_->background = scene.background;
    for (const ColoredMesh& m : scene.meshes) impl_->add_batch(m.positions, m.colors, &m.indices, GL_TRIANGLES, 1.0f);
    for (const TexturedMesh& m : scene.textured) impl_->add_textured(m);
    for (const PointSet& p : scene.points) impl_->add_batch(p.positions, p.colors, nullptr, GL_POINTS, p.size_px);
    for (const LineSet& l : scene.lines) impl_->add_batch(l.positions, l.colors, nullptr, GL_LINES, 1.0f);
}

cv::Mat OffscreenRenderer::render(const Camera& camera) {
    Impl& s = *impl_;
    eglMakeCurrent(s.display, EGL_NO_SURFACE, EGL_NO_SURFACE, s.context);
    glBindFramebuffer(GL_FRAMEBUFFER, s.fbo);
    glViewport(0, 0, s.width, s.height);
    glClearColor(s.background.x(), s.background.y(), s.background.z(), 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glUseProgram(s.program);
    const Eigen::Matrix4f vp = camera.projection(static_cast<double>(s.width) / s.height) * camera.view();
    glUniformMatrix4fv(glGetUniformLocation(s.program, "view_projection"), 1, GL_FALSE, vp.data());
    const Eigen::Vector3f eye = camera.eye.cast<float>();
    glUniform3f(glGetUniformLocation(s.program, "eye"), eye.x(), eye.y(), eye.z());
    const GLint lit = glGetUniformLocation(s.program, "lit"), point_size = glGetUniformLocation(s.program, "point_size");
    const GLint textured = glGetUniformLocation(s.program, "textured");
    glUniform1i(glGetUniformLocation(s.program, "picture"), 0);
    glActiveTexture(GL_TEXTURE0);
    for (const Batch& b : s.batches) {
        glUniform1i(lit, b.mode == GL_TRIANGLES && !b.texture ? 1 : 0);  // a picture has its own light
        glUniform1i(textured, b.texture ? 1 : 0);
        glUniform1f(point_size, b.point_size);
        glBindTexture(GL_TEXTURE_2D, b.texture);
        glBindVertexArray(b.vao);
        if (b.indexed) {
            glDrawElements(b.mode, b.count, GL_UNSIGNED_INT, nullptr);
        } else {
            glDrawArrays(b.mode, 0, b.count);
        }
    }
    glBindVertexArray(0);
    glBindTexture(GL_TEXTURE_2D, 0);
    cv::Mat rgba(s.height, s.width, CV_8UC4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, s.width, s.height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data);
    cv::Mat bgr, flipped;
    cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);
    cv::flip(bgr, flipped, 0);  // GL's rows go up
    return flipped;
}

}  // namespace nbv::station
