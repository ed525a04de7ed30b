#include "render/renderer.h"

#include <GL/osmesa.h>
#include <GL/glcorearb.h>

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "render/draw_list.h"
#include "render/palette.h"
#include "render/render_error.h"
#include "render/scene_painter.h"

namespace irslam::render {
namespace {

// osmesa.h pulls in GL/gl.h, which defines GL_VERSION_1_1 and so hides glcorearb.h's
// OpenGL 1.1 pointer typedefs; the one 1.1 function used is typed here.
using PfnDrawArrays = void(APIENTRYP)(GLenum mode, GLint first, GLsizei count);

// The OpenGL functions the renderer uses, resolved through OSMesaGetProcAddress (a core
// context exports no symbols to link against).
#define IRSLAM_GL_FUNCTIONS(X)                                              \
  X(PFNGLGETSTRINGPROC, GetString)                                          \
  X(PFNGLGETERRORPROC, GetError)                                            \
  X(PFNGLGETINTEGERVPROC, GetIntegerv)                                      \
  X(PFNGLVIEWPORTPROC, Viewport)                                            \
  X(PFNGLSCISSORPROC, Scissor)                                              \
  X(PFNGLCLEARCOLORPROC, ClearColor)                                        \
  X(PFNGLCLEARSTENCILPROC, ClearStencil)                                    \
  X(PFNGLCLEARPROC, Clear)                                                  \
  X(PFNGLENABLEPROC, Enable)                                                \
  X(PFNGLDISABLEPROC, Disable)                                              \
  X(PFNGLBLENDFUNCSEPARATEPROC, BlendFuncSeparate)                          \
  X(PFNGLCOLORMASKPROC, ColorMask)                                          \
  X(PFNGLSTENCILFUNCPROC, StencilFunc)                                      \
  X(PFNGLSTENCILOPPROC, StencilOp)                                          \
  X(PFNGLSTENCILMASKPROC, StencilMask)                                      \
  X(PFNGLGENFRAMEBUFFERSPROC, GenFramebuffers)                              \
  X(PFNGLDELETEFRAMEBUFFERSPROC, DeleteFramebuffers)                        \
  X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer)                              \
  X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, FramebufferRenderbuffer)              \
  X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, CheckFramebufferStatus)                \
  X(PFNGLGENRENDERBUFFERSPROC, GenRenderbuffers)                            \
  X(PFNGLDELETERENDERBUFFERSPROC, DeleteRenderbuffers)                      \
  X(PFNGLBINDRENDERBUFFERPROC, BindRenderbuffer)                            \
  X(PFNGLRENDERBUFFERSTORAGEPROC, RenderbufferStorage)                      \
  X(PFNGLRENDERBUFFERSTORAGEMULTISAMPLEPROC, RenderbufferStorageMultisample) \
  X(PFNGLBLITFRAMEBUFFERPROC, BlitFramebuffer)                              \
  X(PFNGLREADBUFFERPROC, ReadBuffer)                                        \
  X(PFNGLPIXELSTOREIPROC, PixelStorei)                                      \
  X(PFNGLREADPIXELSPROC, ReadPixels)                                        \
  X(PFNGLCREATESHADERPROC, CreateShader)                                    \
  X(PFNGLSHADERSOURCEPROC, ShaderSource)                                    \
  X(PFNGLCOMPILESHADERPROC, CompileShader)                                  \
  X(PFNGLGETSHADERIVPROC, GetShaderiv)                                      \
  X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)                            \
  X(PFNGLDELETESHADERPROC, DeleteShader)                                    \
  X(PFNGLCREATEPROGRAMPROC, CreateProgram)                                  \
  X(PFNGLATTACHSHADERPROC, AttachShader)                                    \
  X(PFNGLLINKPROGRAMPROC, LinkProgram)                                      \
  X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                                    \
  X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)                          \
  X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                                  \
  X(PFNGLUSEPROGRAMPROC, UseProgram)                                        \
  X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)                        \
  X(PFNGLUNIFORM2FPROC, Uniform2f)                                          \
  X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays)                              \
  X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays)                        \
  X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)                              \
  X(PFNGLGENBUFFERSPROC, GenBuffers)                                        \
  X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                                  \
  X(PFNGLBINDBUFFERPROC, BindBuffer)                                        \
  X(PFNGLBUFFERDATAPROC, BufferData)                                        \
  X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer)                      \
  X(PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray)              \
  X(PfnDrawArrays, DrawArrays)

struct Gl {
#define IRSLAM_GL_MEMBER(type, name) type name = nullptr;
  IRSLAM_GL_FUNCTIONS(IRSLAM_GL_MEMBER)
#undef IRSLAM_GL_MEMBER

  void Load() {
#define IRSLAM_GL_LOAD(type, name)                                                       \
  name = reinterpret_cast<type>(OSMesaGetProcAddress("gl" #name));                      \
  if (name == nullptr) throw RenderError("render: OpenGL function gl" #name " not found");
    IRSLAM_GL_FUNCTIONS(IRSLAM_GL_LOAD)
#undef IRSLAM_GL_LOAD
  }
};

// Vertices arrive in pixels (origin top-left, y down) and map to NDC with pixel row 0 at
// the bottom of GL's framebuffer, so glReadPixels (bottom row first) yields the top row
// first without a flip.
constexpr const char* kVertexShader = R"(#version 450 core
layout(location = 0) in vec2 position_px;
layout(location = 1) in vec4 color;
uniform vec2 size_px;
out vec4 v_color;
void main() {
  gl_Position = vec4(2.0 * position_px / size_px - 1.0, 0.0, 1.0);
  v_color = color;
}
)";

constexpr const char* kFragmentShader = R"(#version 450 core
in vec4 v_color;
out vec4 frag_color;
void main() { frag_color = v_color; }
)";

}  // namespace

struct Renderer::Impl {
  RendererOptions options;
  OSMesaContext context = nullptr;
  std::vector<unsigned char> dummy_buffer;  // OSMesa needs a buffer to make current
  Gl gl;
  GLuint msaa_fbo = 0, msaa_color = 0, msaa_depth_stencil = 0;
  GLuint resolve_fbo = 0, resolve_color = 0;
  GLuint background_fbo = 0, background_color = 0;  // the last background, multisampled
  GLuint program = 0, vao = 0, vbo = 0;
  GLint size_uniform = -1;
  bool stencil_clean = false;  // all stencil samples are zero
  std::string renderer_name;
  DrawList background, foreground;
  DrawList cached_background;     // what background_fbo holds
  bool background_valid = false;
  // resolve_fbo holds the resolve of msaa_fbo everywhere, and msaa_fbo differs from the
  // background only in the tiles of last_foreground.
  bool in_sync = false;
  std::vector<std::uint8_t> last_foreground;  // tile mask

  void MakeCurrent() {
    if (!OSMesaMakeCurrent(context, dummy_buffer.data(), GL_UNSIGNED_BYTE, 1, 1)) {
      throw RenderError("render: OSMesaMakeCurrent failed");
    }
  }

  GLuint Compile(GLenum type, const char* source) {
    const GLuint s = gl.CreateShader(type);
    gl.ShaderSource(s, 1, &source, nullptr);
    gl.CompileShader(s);
    GLint ok = 0;
    gl.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      char log[2048] = {};
      gl.GetShaderInfoLog(s, sizeof log, nullptr, log);
      throw RenderError(std::string("render: shader does not compile: ") + log);
    }
    return s;
  }

  void Create() {
    const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA,
                           OSMESA_DEPTH_BITS, 0,
                           OSMESA_STENCIL_BITS, 0,
                           OSMESA_ACCUM_BITS, 0,
                           OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION, 4,
                           OSMESA_CONTEXT_MINOR_VERSION, 5,
                           0};
    context = OSMesaCreateContextAttribs(attribs, nullptr);
    if (context == nullptr) {
      throw RenderError(
          "render: could not create an OSMesa OpenGL 4.5 core context (needs Mesa's "
          "libosmesa6 with llvmpipe)");
    }
    dummy_buffer.assign(4, 0);
    MakeCurrent();
    gl.Load();
    renderer_name = reinterpret_cast<const char*>(gl.GetString(GL_RENDERER));

    const int w = options.width_px, h = options.height_px;
    GLint max_size = 0, max_samples = 0;
    gl.GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
    gl.GetIntegerv(GL_MAX_SAMPLES, &max_samples);
    if (w <= 0 || h <= 0 || w > max_size || h > max_size) {
      throw RenderError("render: image size " + std::to_string(w) + "x" + std::to_string(h) +
                        " outside 1.." + std::to_string(max_size));
    }
    if (options.msaa_samples < 1 || options.msaa_samples > max_samples) {
      throw RenderError("render: msaa_samples = " + std::to_string(options.msaa_samples) +
                        ", expected 1.." + std::to_string(max_samples));
    }

    gl.GenRenderbuffers(1, &msaa_color);
    gl.BindRenderbuffer(GL_RENDERBUFFER, msaa_color);
    gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, options.msaa_samples, GL_RGBA8, w, h);
    gl.GenRenderbuffers(1, &msaa_depth_stencil);
    gl.BindRenderbuffer(GL_RENDERBUFFER, msaa_depth_stencil);
    gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, options.msaa_samples,
                                      GL_DEPTH24_STENCIL8, w, h);
    gl.GenFramebuffers(1, &msaa_fbo);
    gl.BindFramebuffer(GL_FRAMEBUFFER, msaa_fbo);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, msaa_color);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                               msaa_depth_stencil);
    if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      throw RenderError("render: multisampled framebuffer incomplete");
    }
    if (options.reuse_background) {
      gl.GenRenderbuffers(1, &background_color);
      gl.BindRenderbuffer(GL_RENDERBUFFER, background_color);
      gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, options.msaa_samples, GL_RGBA8, w, h);
      gl.GenFramebuffers(1, &background_fbo);
      gl.BindFramebuffer(GL_FRAMEBUFFER, background_fbo);
      gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                 background_color);
      if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
        throw RenderError("render: background framebuffer incomplete");
      }
    }
    gl.GenRenderbuffers(1, &resolve_color);
    gl.BindRenderbuffer(GL_RENDERBUFFER, resolve_color);
    gl.RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    gl.GenFramebuffers(1, &resolve_fbo);
    gl.BindFramebuffer(GL_FRAMEBUFFER, resolve_fbo);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                               resolve_color);
    if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      throw RenderError("render: resolve framebuffer incomplete");
    }

    const GLuint vs = Compile(GL_VERTEX_SHADER, kVertexShader);
    const GLuint fs = Compile(GL_FRAGMENT_SHADER, kFragmentShader);
    program = gl.CreateProgram();
    gl.AttachShader(program, vs);
    gl.AttachShader(program, fs);
    gl.LinkProgram(program);
    gl.DeleteShader(vs);
    gl.DeleteShader(fs);
    GLint ok = 0;
    gl.GetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) {
      char log[2048] = {};
      gl.GetProgramInfoLog(program, sizeof log, nullptr, log);
      throw RenderError(std::string("render: shader program does not link: ") + log);
    }
    size_uniform = gl.GetUniformLocation(program, "size_px");

    gl.GenVertexArrays(1, &vao);
    gl.BindVertexArray(vao);
    gl.GenBuffers(1, &vbo);
    gl.BindBuffer(GL_ARRAY_BUFFER, vbo);
    static_assert(sizeof(Vertex) == 12);
    gl.VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(Vertex), nullptr);
    gl.VertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(Vertex),
                           reinterpret_cast<const void*>(2 * sizeof(float)));
    gl.EnableVertexAttribArray(0);
    gl.EnableVertexAttribArray(1);
  }

  void Destroy() {
    if (context == nullptr) return;
    if (OSMesaMakeCurrent(context, dummy_buffer.data(), GL_UNSIGNED_BYTE, 1, 1) &&
        gl.DeleteBuffers != nullptr) {
      gl.DeleteBuffers(1, &vbo);
      gl.DeleteVertexArrays(1, &vao);
      gl.DeleteProgram(program);
      gl.DeleteFramebuffers(1, &msaa_fbo);
      gl.DeleteFramebuffers(1, &resolve_fbo);
      gl.DeleteFramebuffers(1, &background_fbo);
      gl.DeleteRenderbuffers(1, &background_color);
      gl.DeleteRenderbuffers(1, &msaa_color);
      gl.DeleteRenderbuffers(1, &msaa_depth_stencil);
      gl.DeleteRenderbuffers(1, &resolve_color);
    }
    OSMesaDestroyContext(context);
    context = nullptr;
  }

  // Draws a list into the bound framebuffer; leaves the scissor and stencil tests off.
  void Submit(const DrawList& list) {
    const std::vector<Vertex>& v = list.vertices();
    if (v.empty()) return;
    gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(v.size() * sizeof(Vertex)), v.data(),
                  GL_STREAM_DRAW);
    bool scissor = false;
    for (const DrawBatch& b : list.batches()) {
      if (b.clipped != scissor) {
        (b.clipped ? gl.Enable : gl.Disable)(GL_SCISSOR_TEST);
        scissor = b.clipped;
      }
      // Pixel rows map to GL window rows one to one (row 0 at the bottom, see the shader).
      if (b.clipped) gl.Scissor(b.clip.x0, b.clip.y0, b.clip.x1 - b.clip.x0, b.clip.y1 - b.clip.y0);
      if (b.kind == DrawBatch::Kind::kTriangles) {
        gl.DrawArrays(GL_TRIANGLES, b.first, b.count);
        continue;
      }
      // Even-odd fill: every fan toggles bit 0 (GL_INVERT); the cover paints where it is
      // set and clears it again (GL_ZERO) for the next polygon.
      gl.Enable(GL_STENCIL_TEST);
      gl.StencilMask(0x01);
      gl.ColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
      gl.StencilFunc(GL_ALWAYS, 0, 0x01);
      gl.StencilOp(GL_KEEP, GL_KEEP, GL_INVERT);
      gl.DrawArrays(GL_TRIANGLES, b.first, b.count);
      gl.ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
      gl.StencilFunc(GL_EQUAL, 1, 0x01);
      gl.StencilOp(GL_ZERO, GL_ZERO, GL_ZERO);
      gl.DrawArrays(GL_TRIANGLES, b.cover_first, b.cover_count);
      gl.Disable(GL_STENCIL_TEST);
    }
    if (scissor) gl.Disable(GL_SCISSOR_TEST);
  }

  void Blit(GLuint from, GLuint to, const ClipRect& r) {
    if (r.x1 <= r.x0 || r.y1 <= r.y0) return;
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, from);
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, to);
    gl.BlitFramebuffer(r.x0, r.y0, r.x1, r.y1, r.x0, r.y0, r.x1, r.y1, GL_COLOR_BUFFER_BIT,
                       GL_NEAREST);
  }

  // Dirty-region bookkeeping on a grid of kTile × kTile pixel tiles: which tiles a list's
  // triangles can touch (each triangle's bounding box grown by 2 px for its samples'
  // footprint and float rounding). Thin lines across the room touch few tiles.
  static constexpr int kTile = 32;
  int tiles_x() const { return (options.width_px + kTile - 1) / kTile; }
  int tiles_y() const { return (options.height_px + kTile - 1) / kTile; }

  std::vector<std::uint8_t> Footprint(const DrawList& list) const {
    const int tx = tiles_x(), ty = tiles_y();
    std::vector<std::uint8_t> mask(static_cast<std::size_t>(tx) * ty, 0);
    const std::vector<Vertex>& v = list.vertices();
    for (std::size_t i = 0; i + 2 < v.size(); i += 3) {
      const float x0 = std::min({v[i].x, v[i + 1].x, v[i + 2].x}) - 2.0f;
      const float x1 = std::max({v[i].x, v[i + 1].x, v[i + 2].x}) + 2.0f;
      const float y0 = std::min({v[i].y, v[i + 1].y, v[i + 2].y}) - 2.0f;
      const float y1 = std::max({v[i].y, v[i + 1].y, v[i + 2].y}) + 2.0f;
      const int a0 = std::clamp(static_cast<int>(std::floor(x0 / kTile)), 0, tx - 1);
      const int a1 = std::clamp(static_cast<int>(std::floor(x1 / kTile)), 0, tx - 1);
      const int b0 = std::clamp(static_cast<int>(std::floor(y0 / kTile)), 0, ty - 1);
      const int b1 = std::clamp(static_cast<int>(std::floor(y1 / kTile)), 0, ty - 1);
      if (x1 < 0 || y1 < 0 || x0 > options.width_px || y0 > options.height_px) continue;
      for (int b = b0; b <= b1; ++b) {
        std::fill(mask.begin() + b * tx + a0, mask.begin() + b * tx + a1 + 1, 1);
      }
    }
    return mask;
  }

  // Blits the marked tiles: horizontal runs of marked tiles, merged with the run of the
  // same columns in the row above, so a band of tiles is one call.
  void BlitTiles(GLuint from, GLuint to, const std::vector<std::uint8_t>& mask) {
    const int tx = tiles_x(), ty = tiles_y(), w = options.width_px, h = options.height_px;
    struct Run {
      int a0, a1, b0, b1;  // tiles [a0, a1) × [b0, b1)
    };
    std::vector<Run> open, next;
    auto flush = [&](const Run& r) {
      Blit(from, to, {r.a0 * kTile, r.b0 * kTile, std::min(w, r.a1 * kTile), std::min(h, r.b1 * kTile)});
    };
    for (int b = 0; b < ty; ++b) {
      next.clear();
      for (int a = 0; a < tx;) {
        if (!mask[b * tx + a]) {
          ++a;
          continue;
        }
        int end = a;
        while (end < tx && mask[b * tx + end]) ++end;
        Run run{a, end, b, b + 1};
        for (Run& o : open) {
          if (o.a0 == a && o.a1 == end) {
            run.b0 = o.b0;
            o.a0 = o.a1 = -1;  // continued below
          }
        }
        next.push_back(run);
        a = end;
      }
      for (const Run& o : open) {
        if (o.a0 >= 0) flush(o);
      }
      std::swap(open, next);
    }
    for (const Run& o : open) flush(o);
  }

  void Draw(const Scene& scene, Image* image) {
    const int w = options.width_px, h = options.height_px;
    const ClipRect whole{0, 0, w, h};
    const Layout layout = ComputeLayout(scene, w, h);
    PaintScene(scene, layout, &background, &foreground);

    MakeCurrent();
    gl.Viewport(0, 0, w, h);
    gl.UseProgram(program);
    gl.Uniform2f(size_uniform, static_cast<float>(w), static_cast<float>(h));
    gl.BindVertexArray(vao);
    gl.BindBuffer(GL_ARRAY_BUFFER, vbo);
    gl.Enable(GL_BLEND);
    // Straight alpha for colour; alpha accumulates so the target stays opaque.
    gl.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    gl.Disable(GL_DEPTH_TEST);
    gl.Disable(GL_CULL_FACE);
    gl.Disable(GL_SCISSOR_TEST);
    if (options.msaa_samples > 1) gl.Enable(GL_MULTISAMPLE);

    gl.BindFramebuffer(GL_FRAMEBUFFER, msaa_fbo);
    // Every stencil fill leaves the bits it touched at zero (its cover clears them), so the
    // stencil buffer only needs clearing after a frame that did not finish.
    if (!stencil_clean) {
      gl.ClearStencil(0);
      gl.StencilMask(0xFF);
      gl.Clear(GL_STENCIL_BUFFER_BIT);
    }
    stencil_clean = false;
    const bool was_in_sync = in_sync;
    in_sync = false;

    // The background of consecutive frames is usually the same (the world does not move):
    // its multisampled pixels are kept and copied sample for sample, which gives exactly the
    // pixels drawing it again would. Only where the last frame's foreground drew must it be
    // restored, and only there and where this frame's foreground draws can the resolved
    // picture change.
    std::optional<std::vector<std::uint8_t>> changed;  // tiles; unset: everything
    if (options.reuse_background && background_valid && background.SameAs(cached_background)) {
      if (was_in_sync) {
        BlitTiles(background_fbo, msaa_fbo, last_foreground);
        changed = last_foreground;
      } else {
        Blit(background_fbo, msaa_fbo, whole);
      }
      gl.BindFramebuffer(GL_FRAMEBUFFER, msaa_fbo);
    } else {
      background_valid = false;
      const Rgba bg = palette::kBackground;
      gl.ClearColor(bg.r / 255.0f, bg.g / 255.0f, bg.b / 255.0f, 1.0f);
      gl.Clear(GL_COLOR_BUFFER_BIT);
      Submit(background);
      if (options.reuse_background) {
        Blit(msaa_fbo, background_fbo, whole);
        gl.BindFramebuffer(GL_FRAMEBUFFER, msaa_fbo);
        std::swap(cached_background, background);
        background_valid = true;
      }
    }
    Submit(foreground);
    last_foreground = Footprint(foreground);
    // Resolve the samples where this frame or the last drew a foreground.
    if (changed) {
      for (std::size_t i = 0; i < changed->size(); ++i) (*changed)[i] |= last_foreground[i];
      BlitTiles(msaa_fbo, resolve_fbo, *changed);
    } else {
      Blit(msaa_fbo, resolve_fbo, whole);
    }
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo);
    gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
    gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
    image->width = w;
    image->height = h;
    image->rgb.resize(static_cast<std::size_t>(w) * h * 3);
    gl.ReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, image->rgb.data());
    const GLenum err = gl.GetError();
    if (err != GL_NO_ERROR) {
      throw RenderError("render: OpenGL error " + std::to_string(err) + " while drawing");
    }
    stencil_clean = true;
    in_sync = options.reuse_background;
  }
};

Renderer::Renderer(const RendererOptions& options) : impl_(std::make_unique<Impl>()) {
  impl_->options = options;
  try {
    impl_->Create();
  } catch (...) {
    impl_->Destroy();
    throw;
  }
}

Renderer::~Renderer() { impl_->Destroy(); }

Image Renderer::Render(const Scene& scene) {
  Image image;
  impl_->Draw(scene, &image);
  return image;
}

void Renderer::Render(const Scene& scene, Image* image) { impl_->Draw(scene, image); }

Layout Renderer::LayoutFor(const Scene& scene) const {
  return ComputeLayout(scene, impl_->options.width_px, impl_->options.height_px);
}

int Renderer::width_px() const { return impl_->options.width_px; }
int Renderer::height_px() const { return impl_->options.height_px; }
const char* Renderer::gl_renderer() const { return impl_->renderer_name.c_str(); }

}  // namespace irslam::render
