#include "render/renderer.h"

#include <GL/osmesa.h>
#include <GL/glcorearb.h>

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "render/draw_list.h"
#include "render/palette.h"
#include "render/render_error.h"
#include "render/scene_painter.h"

namespace irslam::render {
namespace {

// osmesa.h pulls in GL/gl.h, which defines GL_VERSION_1_1 and so hides glcorearb.h's
// OpenGL 1.1 pointer typedefs; the 1.1 functions used are typed here.
using PfnDrawArrays = void(APIENTRYP)(GLenum mode, GLint first, GLsizei count);
using PfnGenTextures = void(APIENTRYP)(GLsizei n, GLuint* textures);
using PfnDeleteTextures = void(APIENTRYP)(GLsizei n, const GLuint* textures);
using PfnTexSubImage2D = void(APIENTRYP)(GLenum target, GLint level, GLint xoffset, GLint yoffset,
                                         GLsizei width, GLsizei height, GLenum format, GLenum type,
                                         const void* pixels);
using PfnBindTexture = void(APIENTRYP)(GLenum target, GLuint texture);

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
  X(PFNGLUNIFORM1IPROC, Uniform1i)                                          \
  X(PfnGenTextures, GenTextures)                                             \
  X(PfnDeleteTextures, DeleteTextures)                                      \
  X(PfnTexSubImage2D, TexSubImage2D)                                        \
  X(PfnBindTexture, BindTexture)                                             \
  X(PFNGLACTIVETEXTUREPROC, ActiveTexture)                                  \
  X(PFNGLTEXSTORAGE2DPROC, TexStorage2D)                                    \
  X(PFNGLTEXSTORAGE2DMULTISAMPLEPROC, TexStorage2DMultisample)              \
  X(PFNGLFRAMEBUFFERTEXTURE2DPROC, FramebufferTexture2D)                    \
  X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays)                              \
  X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays)                        \
  X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)                              \
  X(PFNGLGENBUFFERSPROC, GenBuffers)                                        \
  X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                                  \
  X(PFNGLBINDBUFFERPROC, BindBuffer)                                        \
  X(PFNGLBUFFERDATAPROC, BufferData)                                        \
  X(PFNGLBUFFERSUBDATAPROC, BufferSubData)                                  \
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

// The same, drawing only in the marked tiles of this frame: one texel per %d px tile, zero
// where the tile is left as it is. A tile is whole pixels, so discarding the pixel is
// discarding exactly the tile's samples; the colour written elsewhere is the plain shader's.
constexpr const char* kMaskedFragmentShader = R"(#version 450 core
in vec4 v_color;
uniform sampler2D tile_mask;
out vec4 frag_color;
void main() {
  if (texelFetch(tile_mask, ivec2(gl_FragCoord.xy) / %d, 0).r == 0.0) discard;
  frag_color = v_color;
}
)";

// The multisample resolve, as Mesa's blitter does it for glBlitFramebuffer (u_simple_shaders.c,
// util_make_fs_msaa_resolve): the samples fetched in order, summed in float from zero and
// scaled by 1/N, stored without blending. One draw call resolves any set of rectangles,
// where the blit resolves one rectangle per call. %d: the sample count.
constexpr const char* kResolveShader = R"(#version 450 core
uniform sampler2DMS samples;
out vec4 frag_color;
void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  vec4 sum = vec4(0.0);
  for (int i = 0; i < %d; ++i) sum += texelFetch(samples, p, i);
  frag_color = sum * (1.0 / float(%d));
}
)";

}  // namespace

struct Renderer::Impl {
  RendererOptions options;
  OSMesaContext context = nullptr;
  std::vector<unsigned char> dummy_buffer;  // OSMesa needs a buffer to make current
  Gl gl;
  GLuint msaa_fbo = 0, msaa_color = 0, msaa_depth_stencil = 0;
  GLuint resolve_fbo = 0, resolve_color = 0;
  // A vertex array with its own buffer: `lists` for the draw lists, `rects` for the
  // rectangles the resolve covers.
  struct VertexStream {
    GLuint vao = 0, vbo = 0;
    std::size_t capacity_bytes = 0;
  };
  VertexStream lists, rects;
  GLuint program = 0;
  GLint size_uniform = -1;
  GLuint masked_program = 0;  // `program` drawing only in the tiles of tile_mask_texture
  GLint masked_size_uniform = -1;
  GLuint tile_mask_texture = 0;  // one R8 texel per tile, on texture unit 1
  std::vector<std::uint8_t> tile_mask_texels;  // scratch
  GLuint resolve_program = 0;  // msaa_color (a multisample texture) → resolve_fbo
  GLint resolve_size_uniform = -1;
  bool stencil_clean = false;  // all stencil samples are zero
  std::string renderer_name;
  DrawList background, foreground;
  // The backgrounds of recent frames, multisampled, the least recently used replaced first.
  // A run's frames alternate between a few (the legend lists the beams only while a scan is
  // shown), so one cached background would be redrawn in most frames.
  struct CachedBackground {
    DrawList list;                 // what it was drawn from
    GLuint fbo = 0, color = 0;     // created on first use
    std::uint64_t last_used = 0;
    bool valid = false;
  };
  std::vector<CachedBackground> backgrounds;
  std::uint64_t use_count = 0;
  // One triangle of a foreground as a tile sees it: what it is (a triangle, a stencil fan, a
  // stencil cover), its clip and its vertices. A tile's samples are a function of the
  // background and of the sequence of triangles that can touch it, nothing else (the
  // stencil's fill bit is zero before every frame).
  struct TriangleRef {
    std::uint32_t vertex;  // first of its three vertices
    std::uint32_t batch;
    std::uint8_t role;     // 0 triangle, 1 stencil fan, 2 stencil cover
  };
  // Per tile, the foreground's triangles that can touch it, in drawing order.
  struct TileLists {
    std::vector<std::uint32_t> offsets;  // tile t: refs[offsets[t], offsets[t + 1])
    std::vector<TriangleRef> refs;
  };
  // When in_sync: msaa_fbo holds backgrounds[current_background] with last_foreground_list
  // drawn on it, resolve_fbo its resolve, and `frame` resolve_fbo's pixels.
  bool in_sync = false;
  int current_background = -1;
  DrawList last_foreground_list;
  TileLists last_tiles, tiles;
  std::vector<std::pair<std::uint32_t, TriangleRef>> tile_pairs;  // scratch
  std::vector<Vertex> rect_vertices;                              // scratch
  std::vector<std::uint32_t> common_prefix, common_suffix;       // scratch, per tile
  std::vector<std::uint8_t> last_changed_lists;                   // scratch, per tile
  std::vector<std::uint8_t> blocks;                               // scratch, per kBlock cell
  std::vector<std::uint8_t> needed;                               // scratch, per triangle
  std::vector<Vertex> part_vertices;                              // scratch
  std::vector<DrawBatch> part_batches;                            // scratch
  Image frame;
  RenderStats stats;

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

  GLuint Link(const char* vertex_source, const char* fragment_source) {
    const GLuint vs = Compile(GL_VERTEX_SHADER, vertex_source);
    const GLuint fs = Compile(GL_FRAGMENT_SHADER, fragment_source);
    const GLuint p = gl.CreateProgram();
    gl.AttachShader(p, vs);
    gl.AttachShader(p, fs);
    gl.LinkProgram(p);
    gl.DeleteShader(vs);
    gl.DeleteShader(fs);
    GLint ok = 0;
    gl.GetProgramiv(p, GL_LINK_STATUS, &ok);
    if (!ok) {
      char log[2048] = {};
      gl.GetProgramInfoLog(p, sizeof log, nullptr, log);
      gl.DeleteProgram(p);
      throw RenderError(std::string("render: shader program does not link: ") + log);
    }
    return p;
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

    gl.GenTextures(1, &msaa_color);
    gl.BindTexture(GL_TEXTURE_2D_MULTISAMPLE, msaa_color);
    gl.TexStorage2DMultisample(GL_TEXTURE_2D_MULTISAMPLE, options.msaa_samples, GL_RGBA8, w, h,
                               GL_TRUE);
    gl.BindTexture(GL_TEXTURE_2D_MULTISAMPLE, 0);
    gl.GenRenderbuffers(1, &msaa_depth_stencil);
    gl.BindRenderbuffer(GL_RENDERBUFFER, msaa_depth_stencil);
    gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, options.msaa_samples,
                                      GL_DEPTH24_STENCIL8, w, h);
    gl.GenFramebuffers(1, &msaa_fbo);
    gl.BindFramebuffer(GL_FRAMEBUFFER, msaa_fbo);
    gl.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D_MULTISAMPLE,
                            msaa_color, 0);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                               msaa_depth_stencil);
    if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      throw RenderError("render: multisampled framebuffer incomplete");
    }
    if (options.background_cache < 1) {
      throw RenderError("render: background_cache = " + std::to_string(options.background_cache) +
                        ", expected at least 1");
    }
    if (options.reuse_background) backgrounds.resize(static_cast<std::size_t>(options.background_cache));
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

    program = Link(kVertexShader, kFragmentShader);
    size_uniform = gl.GetUniformLocation(program, "size_px");
    char masked_source[1024];
    std::snprintf(masked_source, sizeof masked_source, kMaskedFragmentShader, kTile);
    masked_program = Link(kVertexShader, masked_source);
    masked_size_uniform = gl.GetUniformLocation(masked_program, "size_px");
    gl.UseProgram(masked_program);
    gl.Uniform1i(gl.GetUniformLocation(masked_program, "tile_mask"), 1);
    gl.Uniform2f(masked_size_uniform, static_cast<float>(w), static_cast<float>(h));
    gl.GenTextures(1, &tile_mask_texture);
    gl.ActiveTexture(GL_TEXTURE1);
    gl.BindTexture(GL_TEXTURE_2D, tile_mask_texture);
    gl.TexStorage2D(GL_TEXTURE_2D, 1, GL_R8, tiles_x(), tiles_y());
    gl.ActiveTexture(GL_TEXTURE0);
    char resolve_source[1024];
    std::snprintf(resolve_source, sizeof resolve_source, kResolveShader, options.msaa_samples,
                  options.msaa_samples);
    resolve_program = Link(kVertexShader, resolve_source);
    resolve_size_uniform = gl.GetUniformLocation(resolve_program, "size_px");
    gl.UseProgram(resolve_program);
    gl.Uniform1i(gl.GetUniformLocation(resolve_program, "samples"), 0);
    gl.UseProgram(0);

    for (VertexStream* stream : {&lists, &rects}) {
      gl.GenVertexArrays(1, &stream->vao);
      gl.BindVertexArray(stream->vao);
      gl.GenBuffers(1, &stream->vbo);
      gl.BindBuffer(GL_ARRAY_BUFFER, stream->vbo);
      static_assert(sizeof(Vertex) == 12);
      gl.VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(Vertex), nullptr);
      gl.VertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(Vertex),
                             reinterpret_cast<const void*>(2 * sizeof(float)));
      gl.EnableVertexAttribArray(0);
      gl.EnableVertexAttribArray(1);
    }
  }

  void Destroy() {
    if (context == nullptr) return;
    if (OSMesaMakeCurrent(context, dummy_buffer.data(), GL_UNSIGNED_BYTE, 1, 1) &&
        gl.DeleteBuffers != nullptr) {
      for (VertexStream* stream : {&lists, &rects}) {
        gl.DeleteBuffers(1, &stream->vbo);
        gl.DeleteVertexArrays(1, &stream->vao);
      }
      gl.DeleteProgram(program);
      gl.DeleteProgram(resolve_program);
      gl.DeleteProgram(masked_program);
      gl.DeleteTextures(1, &tile_mask_texture);
      gl.DeleteFramebuffers(1, &msaa_fbo);
      gl.DeleteFramebuffers(1, &resolve_fbo);
      for (CachedBackground& b : backgrounds) {
        gl.DeleteFramebuffers(1, &b.fbo);
        gl.DeleteRenderbuffers(1, &b.color);
      }
      gl.DeleteTextures(1, &msaa_color);
      gl.DeleteRenderbuffers(1, &msaa_depth_stencil);
      gl.DeleteRenderbuffers(1, &resolve_color);
    }
    OSMesaDestroyContext(context);
    context = nullptr;
  }

  // Uploads vertices into a stream's buffer, grown geometrically and otherwise rewritten in
  // place (a buffer allocated per upload costs page faults in every frame), and binds it.
  void Upload(VertexStream* stream, const Vertex* v, std::size_t n) {
    gl.BindVertexArray(stream->vao);
    gl.BindBuffer(GL_ARRAY_BUFFER, stream->vbo);
    const std::size_t bytes = n * sizeof(Vertex);
    if (bytes > stream->capacity_bytes) {
      stream->capacity_bytes = std::max(bytes, 2 * stream->capacity_bytes);
      gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(stream->capacity_bytes), nullptr,
                    GL_DYNAMIC_DRAW);
    }
    gl.BufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(bytes), v);
  }

  // Draws a list into the bound framebuffer; leaves the scissor and stencil tests off.
  // `masked`: only in the tiles of the last UploadTileMask.
  void Submit(const DrawList& list, bool masked = false) {
    Submit(list.vertices(), list.batches(), masked);
  }
  void Submit(const std::vector<Vertex>& v, const std::vector<DrawBatch>& batches, bool masked) {
    if (v.empty()) return;
    Upload(&lists, v.data(), v.size());
    if (masked) gl.UseProgram(masked_program);
    bool scissor = false;
    for (const DrawBatch& b : batches) {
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
      // set and clears it again (GL_ZERO) for the next polygon. Masked, the discarded pixels
      // write no stencil either, so outside the tiles bit 0 stays zero.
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
    if (masked) gl.UseProgram(program);
  }

  // Two triangles per rectangle covering the marked tiles (everything: null), uploaded to
  // the rects stream. The rectangles' edges lie on pixel edges, so they cover exactly the
  // tiles' samples.
  void AddRect(const ClipRect& r) {
    const float x0 = static_cast<float>(r.x0), x1 = static_cast<float>(r.x1);
    const float y0 = static_cast<float>(r.y0), y1 = static_cast<float>(r.y1);
    for (const auto& [x, y] : {std::pair{x0, y0}, {x1, y0}, {x1, y1}, {x0, y0}, {x1, y1}, {x0, y1}}) {
      rect_vertices.push_back({x, y, Rgba{}});
    }
  }
  std::size_t RectArea(std::size_t first, std::size_t count) const {
    double area = 0.0;
    for (std::size_t i = first; i + 6 <= first + count; i += 6) {
      area += (rect_vertices[i + 1].x - rect_vertices[i].x) * (rect_vertices[i + 2].y - rect_vertices[i].y);
    }
    return static_cast<std::size_t>(area);
  }
  void UploadTileRects(const std::vector<std::uint8_t>* mask) {
    rect_vertices.clear();
    if (mask) {
      ForEachRun(*mask, [&](const ClipRect& r) { AddRect(r); });
    } else {
      AddRect({0, 0, options.width_px, options.height_px});
    }
    if (!rect_vertices.empty()) Upload(&rects, rect_vertices.data(), rect_vertices.size());
  }

  // The resolve of a masked frame, finer than its tiles: a changed tile's two triangle lists
  // (ChangedTiles) are a common prefix P, a middle that differs (X in the last frame, Y in
  // this one) and a common suffix S. A sample that no triangle of X or Y covers is covered by
  // the same triangles of P and S in the same order on the same background in both frames, so
  // it is drawn as it was; only the samples under X or Y can change. Only the kBlock × kBlock pixel blocks such triangles can touch (grown by kMargin)
  // are resolved; the tiles whose background changed are resolved whole. Stencil fans write
  // no colour (their covers do, and come after them), so they are left out. The rectangles
  // are appended to rect_vertices and uploaded.
  static constexpr int kBlock = 4;
  void AddResolveBlocks(const std::vector<std::uint8_t>& background_changed) {
    const int tx = tiles_x(), w = options.width_px, h = options.height_px;
    const int bx = (w + kBlock - 1) / kBlock, by = (h + kBlock - 1) / kBlock;
    constexpr int kPer = kTile / kBlock;
    static_assert(kTile % kBlock == 0);
    blocks.assign(static_cast<std::size_t>(bx) * by, 0);
    const std::vector<std::uint8_t>& tile_changed = last_changed_lists;
    auto mark_tile = [&](int t) {
      const int ta = t % tx, tb = t / tx;
      for (int b = tb * kPer; b < std::min(by, (tb + 1) * kPer); ++b) {
        std::fill(blocks.begin() + b * bx + ta * kPer, blocks.begin() + b * bx + std::min(bx, (ta + 1) * kPer), 1);
      }
    };
    auto mark_triangles = [&](int t, const DrawList& list, const TileLists& lists) {
      const int ta = t % tx, tb = t / tx;
      const int a_lo = ta * kPer, a_hi = std::min(bx, (ta + 1) * kPer) - 1;
      const int b_lo = tb * kPer, b_hi = std::min(by, (tb + 1) * kPer) - 1;
      const std::vector<Vertex>& v = list.vertices();
      for (std::uint32_t i = lists.offsets[t] + common_prefix[static_cast<std::size_t>(t)];
           i < lists.offsets[t + 1] - common_suffix[static_cast<std::size_t>(t)]; ++i) {
        const TriangleRef& ref = lists.refs[i];
        if (ref.role == 1) continue;
        // Only the tile's rows of blocks are visited (a long triangle crosses many tiles).
        ForEachCellSpan(&v[ref.vertex], kBlock, [&](int b, int a0, int a1) {
          a0 = std::max(a0, a_lo);
          a1 = std::min(a1, a_hi);
          if (a0 <= a1) std::fill(blocks.begin() + b * bx + a0, blocks.begin() + b * bx + a1 + 1, 1);
        }, b_lo, b_hi);
      }
    };
    for (std::size_t t = 0; t < tile_changed.size(); ++t) {
      const int ti = static_cast<int>(t);
      if (!background_changed.empty() && background_changed[t]) {
        mark_tile(ti);
      } else if (tile_changed[t]) {
        mark_triangles(ti, last_foreground_list, last_tiles);
        mark_triangles(ti, foreground, tiles);
      }
    }
    ForEachRunOfCells(blocks, kBlock, [&](const ClipRect& r) { AddRect(r); });
    Upload(&rects, rect_vertices.data(), rect_vertices.size());
  }

  // Resolves msaa_color into resolve_fbo in rect_vertices[first, first + count), one draw.
  void ResolveRects(std::size_t first, std::size_t count) {
    if (count == 0) return;
    stats.pixels_resolved += static_cast<std::int64_t>(RectArea(first, count));
    gl.BindVertexArray(rects.vao);
    gl.BindFramebuffer(GL_FRAMEBUFFER, resolve_fbo);
    gl.Disable(GL_BLEND);
    gl.UseProgram(resolve_program);
    gl.Uniform2f(resolve_size_uniform, static_cast<float>(options.width_px),
                 static_cast<float>(options.height_px));
    gl.ActiveTexture(GL_TEXTURE0);
    gl.BindTexture(GL_TEXTURE_2D_MULTISAMPLE, msaa_color);
    gl.DrawArrays(GL_TRIANGLES, static_cast<GLint>(first), static_cast<GLsizei>(count));
    gl.BindTexture(GL_TEXTURE_2D_MULTISAMPLE, 0);
    gl.UseProgram(program);
    gl.Enable(GL_BLEND);
    gl.BindFramebuffer(GL_FRAMEBUFFER, msaa_fbo);
  }

  // The tiles the next masked Submit draws in (masked_program's tile_mask).
  void UploadTileMask(const std::vector<std::uint8_t>& tiles_mask) {
    tile_mask_texels.resize(tiles_mask.size());
    for (std::size_t t = 0; t < tiles_mask.size(); ++t) tile_mask_texels[t] = tiles_mask[t] ? 255 : 0;
    gl.ActiveTexture(GL_TEXTURE1);
    gl.BindTexture(GL_TEXTURE_2D, tile_mask_texture);
    gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    gl.TexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, tiles_x(), tiles_y(), GL_RED, GL_UNSIGNED_BYTE,
                     tile_mask_texels.data());
    gl.ActiveTexture(GL_TEXTURE0);
  }

  void Blit(GLuint from, GLuint to, const ClipRect& r) {
    if (r.x1 <= r.x0 || r.y1 <= r.y0) return;
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, from);
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, to);
    gl.BlitFramebuffer(r.x0, r.y0, r.x1, r.y1, r.x0, r.y0, r.x1, r.y1, GL_COLOR_BUFFER_BIT,
                       GL_NEAREST);
  }

  // Dirty-region bookkeeping on a grid of kTile × kTile pixel tiles. 16 px measured best on
  // late frames of a 10-minute run (bench/video_bench.cc): 8 px tiles change 28 % of the
  // picture instead of 33 % but cost more in per-rectangle calls, 32 px tiles change 42 %.
  static constexpr int kTile = kDirtyTilePx;
  int tiles_x() const { return (options.width_px + kTile - 1) / kTile; }
  int tiles_y() const { return (options.height_px + kTile - 1) / kTile; }

  std::vector<std::uint8_t> EmptyMask() const {
    return std::vector<std::uint8_t>(static_cast<std::size_t>(tiles_x()) * tiles_y(), 0);
  }

  // Calls fn(b, a0, a1) for the tiles [a0, a1] of every tile row b that triangle t can
  // touch: per row, the x-extent of the triangle within the row's band, everything grown by
  // kMargin (the samples' footprint and float rounding), so a long thin diagonal touches
  // the tiles along it, not its bounding box.
  static constexpr float kMargin = 2.0f;
  template <typename Fn>
  void ForEachTileSpan(const Vertex* t, Fn fn) const {
    ForEachCellSpan(t, kTile, fn);
  }
  // Same on a grid of `cell` × `cell` pixel cells.
  // Only the rows [row_lo, row_hi] when given (the same calls as without, minus the others).
  template <typename Fn>
  void ForEachCellSpan(const Vertex* t, int cell, Fn fn, int row_lo = 0,
                       int row_hi = std::numeric_limits<int>::max()) const {
    const int tx = (options.width_px + cell - 1) / cell, ty = (options.height_px + cell - 1) / cell;
    const float w = static_cast<float>(options.width_px), h = static_cast<float>(options.height_px);
    const float x0 = std::min({t[0].x, t[1].x, t[2].x}) - kMargin;
    const float x1 = std::max({t[0].x, t[1].x, t[2].x}) + kMargin;
    const float y0 = std::min({t[0].y, t[1].y, t[2].y}) - kMargin;
    const float y1 = std::max({t[0].y, t[1].y, t[2].y}) + kMargin;
    if (!(x1 >= 0 && y1 >= 0 && x0 <= w && y0 <= h)) return;  // also drops NaN
    const int b0 = std::max(row_lo, std::clamp(static_cast<int>(std::floor(y0 / cell)), 0, ty - 1));
    const int b1 = std::min(row_hi, std::clamp(static_cast<int>(std::floor(y1 / cell)), 0, ty - 1));
    for (int b = b0; b <= b1; ++b) {
      // The triangle within the band [lo, hi] of this tile row grown by the margin.
      const float lo = static_cast<float>(b * cell) - kMargin;
      const float hi = static_cast<float>((b + 1) * cell) + kMargin;
      float xa = std::numeric_limits<float>::infinity(), xb = -xa;
      for (int e = 0; e < 3; ++e) {
        const Vertex& p = t[e];
        const Vertex& q = t[(e + 1) % 3];
        if (p.y >= lo && p.y <= hi) {
          xa = std::min(xa, p.x);
          xb = std::max(xb, p.x);
        }
        for (const float y : {lo, hi}) {  // where edge p–q crosses the band's edges
          if ((p.y < y) != (q.y < y)) {
            const float x = p.x + (q.x - p.x) * ((y - p.y) / (q.y - p.y));
            xa = std::min(xa, x);
            xb = std::max(xb, x);
          }
        }
      }
      if (!(xb >= xa)) continue;
      fn(b, std::clamp(static_cast<int>(std::floor((xa - kMargin) / cell)), 0, tx - 1),
         std::clamp(static_cast<int>(std::floor((xb + kMargin) / cell)), 0, tx - 1));
    }
  }

  // Marks the tiles the triangles of list.vertices()[first, first + count) can touch.
  void AddFootprint(const DrawList& list, int first, int count, std::vector<std::uint8_t>* mask) const {
    const int tx = tiles_x();
    const std::vector<Vertex>& v = list.vertices();
    const std::size_t end =
        std::min(v.size(), static_cast<std::size_t>(first) + static_cast<std::size_t>(count));
    for (std::size_t i = static_cast<std::size_t>(first); i + 3 <= end; i += 3) {
      ForEachTileSpan(&v[i], [&](int b, int a0, int a1) {
        std::fill(mask->begin() + b * tx + a0, mask->begin() + b * tx + a1 + 1, 1);
      });
    }
  }

  // The per-tile triangle lists of a foreground.
  void BuildTileLists(const DrawList& list, TileLists* out) {
    const int tx = tiles_x();
    const std::size_t n = static_cast<std::size_t>(tx) * tiles_y();
    const std::vector<Vertex>& v = list.vertices();
    tile_pairs.clear();
    auto add = [&](std::uint32_t batch, std::uint8_t role, int first, int count) {
      const std::size_t end = std::min(v.size(), static_cast<std::size_t>(first) + count);
      for (std::size_t i = static_cast<std::size_t>(first); i + 3 <= end; i += 3) {
        const TriangleRef ref{static_cast<std::uint32_t>(i), batch, role};
        ForEachTileSpan(&v[i], [&](int b, int a0, int a1) {
          for (int a = a0; a <= a1; ++a) tile_pairs.push_back({static_cast<std::uint32_t>(b * tx + a), ref});
        });
      }
    };
    const std::vector<DrawBatch>& batches = list.batches();
    for (std::size_t k = 0; k < batches.size(); ++k) {
      const DrawBatch& b = batches[k];
      const auto id = static_cast<std::uint32_t>(k);
      if (b.kind == DrawBatch::Kind::kTriangles) {
        add(id, 0, b.first, b.count);
      } else {
        add(id, 1, b.first, b.count);
        add(id, 2, b.cover_first, b.cover_count);
      }
    }
    // Counting sort by tile, stable: each tile's list stays in drawing order.
    out->offsets.assign(n + 1, 0);
    for (const auto& [tile, ref] : tile_pairs) ++out->offsets[tile + 1];
    for (std::size_t t = 0; t < n; ++t) out->offsets[t + 1] += out->offsets[t];
    out->refs.resize(tile_pairs.size());
    std::vector<std::uint32_t> fill(out->offsets.begin(), out->offsets.end() - 1);
    for (const auto& [tile, ref] : tile_pairs) out->refs[fill[tile]++] = ref;
  }

  // Whether the six vertices at v are a Quad's two triangles (a, b, c), (a, c, d) of one
  // colour whose corners a, b, c, d form an axis-aligned rectangle (DrawList::Rect, the
  // coverage layer's runs, text glyphs).
  static bool IsRectPair(const Vertex* v) {
    auto same = [](const Vertex& p, const Vertex& q) { return std::memcmp(&p, &q, sizeof(Vertex)) == 0; };
    if (!same(v[0], v[3]) || !same(v[2], v[4])) return false;
    const Rgba& c = v[0].color;
    for (int k = 1; k < 6; ++k) {
      if (std::memcmp(&v[k].color, &c, sizeof(Rgba)) != 0) return false;
    }
    const Vertex &a = v[0], &b = v[1], &cc = v[2], &d = v[5];
    const bool horizontal_first = a.y == b.y && b.x == cc.x && cc.y == d.y && d.x == a.x;
    const bool vertical_first = a.x == b.x && b.y == cc.y && cc.x == d.x && d.y == a.y;
    return (horizontal_first || vertical_first) && a.x != cc.x && a.y != cc.y;
  }

  // A rectangle pair (IsRectPair) cut to the marked tiles it overlaps, into part_vertices:
  // one rectangle per run of marked tiles in each tile row, each drawn as the same pair
  // (corners mapped to the piece, same order and winding). Within a marked tile the pieces
  // cover exactly the samples the whole rectangle covers: the rectangle's own edges keep
  // their exact coordinates, and the cuts lie on tile edges (whole pixels), where no sample
  // lies; every sample inside a piece is covered by exactly one of its two triangles, as it
  // was by one of the rectangle's, and all are one colour. Drawn whole under the tile mask,
  // the rectangle would cost its whole area however little of it lies in changed tiles.
  void AddRectInTiles(const Vertex* v, const std::vector<std::uint8_t>& tiles_mask) {
    const float rx0 = std::min(v[0].x, v[2].x), rx1 = std::max(v[0].x, v[2].x);
    const float ry0 = std::min(v[0].y, v[2].y), ry1 = std::max(v[0].y, v[2].y);
    const int tx = tiles_x(), ty = tiles_y();
    const float w = static_cast<float>(options.width_px), h = static_cast<float>(options.height_px);
    if (!(rx1 > 0.0f && ry1 > 0.0f && rx0 < w && ry0 < h)) return;  // also drops NaN
    const int a_lo = std::clamp(static_cast<int>(std::floor(rx0 / kTile)), 0, tx - 1);
    const int a_hi = std::clamp(static_cast<int>(std::floor(rx1 / kTile)), 0, tx - 1);
    const int b_lo = std::clamp(static_cast<int>(std::floor(ry0 / kTile)), 0, ty - 1);
    const int b_hi = std::clamp(static_cast<int>(std::floor(ry1 / kTile)), 0, ty - 1);
    for (int row = b_lo; row <= b_hi; ++row) {
      const float py0 = std::max(ry0, static_cast<float>(row * kTile));
      const float py1 = std::min(ry1, static_cast<float>((row + 1) * kTile));
      if (!(py1 > py0)) continue;
      for (int a = a_lo; a <= a_hi;) {
        if (!tiles_mask[static_cast<std::size_t>(row) * tx + a]) {
          ++a;
          continue;
        }
        int end = a;
        while (end <= a_hi && tiles_mask[static_cast<std::size_t>(row) * tx + end]) ++end;
        const float px0 = std::max(rx0, static_cast<float>(a * kTile));
        const float px1 = std::min(rx1, static_cast<float>(end * kTile));
        a = end;
        if (!(px1 > px0)) continue;
        for (int k = 0; k < 6; ++k) {
          Vertex q = v[k];
          q.x = q.x == rx0 ? px0 : px1;
          q.y = q.y == ry0 ? py0 : py1;
          part_vertices.push_back(q);
        }
      }
    }
  }

  // The triangles of `list` that can touch a marked tile (per `lists`), in their batches and
  // order, into part_vertices/part_batches: drawn masked to the marked tiles, the others
  // would draw nothing, so leaving them out spares their rasterisation.
  void SelectPart(const DrawList& list, const TileLists& lists, const std::vector<std::uint8_t>& tiles_mask) {
    const std::vector<Vertex>& v = list.vertices();
    needed.assign(v.size() / 3 + 1, 0);
    for (std::size_t t = 0; t < tiles_mask.size(); ++t) {
      if (!tiles_mask[t]) continue;
      for (std::uint32_t i = lists.offsets[t]; i < lists.offsets[t + 1]; ++i) needed[lists.refs[i].vertex / 3] = 1;
    }
    part_vertices.clear();
    part_batches.clear();
    auto copy = [&](int first, int count, bool split_rects) {
      const int begin = static_cast<int>(part_vertices.size());
      for (int i = first; i + 3 <= first + count; i += 3) {
        const bool need = needed[static_cast<std::size_t>(i) / 3];
        if (split_rects && i + 6 <= first + count && IsRectPair(&v[static_cast<std::size_t>(i)])) {
          if (need || needed[static_cast<std::size_t>(i) / 3 + 1]) AddRectInTiles(&v[static_cast<std::size_t>(i)], tiles_mask);
          i += 3;
          continue;
        }
        if (need) part_vertices.insert(part_vertices.end(), v.begin() + i, v.begin() + i + 3);
      }
      return std::pair{begin, static_cast<int>(part_vertices.size()) - begin};
    };
    for (const DrawBatch& b : list.batches()) {
      DrawBatch p = b;
      const bool triangles = b.kind == DrawBatch::Kind::kTriangles;
      std::tie(p.first, p.count) = copy(b.first, b.count, triangles);
      if (!triangles) {
        std::tie(p.cover_first, p.cover_count) = copy(b.cover_first, b.cover_count, false);
        if (p.cover_count == 0) continue;  // it paints no changed tile
      } else if (p.count == 0) {
        continue;
      }
      part_batches.push_back(p);
    }
  }

  // Tiles whose triangle lists differ between two foregrounds (kind, clip and vertices of
  // every triangle, in order): elsewhere the two draw the same samples on the same
  // background.
  std::vector<std::uint8_t> ChangedTiles(const DrawList& la, const TileLists& ta,
                                         const DrawList& lb, const TileLists& tb,
                                         std::vector<std::uint32_t>* prefix,
                                         std::vector<std::uint32_t>* suffix) const {
    std::vector<std::uint8_t> mask = EmptyMask();
    prefix->assign(mask.size(), 0);
    suffix->assign(mask.size(), 0);
    const std::vector<Vertex>& va = la.vertices();
    const std::vector<Vertex>& vb = lb.vertices();
    const std::vector<DrawBatch>& ba = la.batches();
    const std::vector<DrawBatch>& bb = lb.batches();
    for (std::size_t t = 0; t < mask.size(); ++t) {
      const std::uint32_t a0 = ta.offsets[t], a1 = ta.offsets[t + 1];
      const std::uint32_t b0 = tb.offsets[t], b1 = tb.offsets[t + 1];
      const std::uint32_t n = std::min(a1 - a0, b1 - b0);
      auto same = [&](std::uint32_t ia, std::uint32_t ib) {
        const TriangleRef& ra = ta.refs[ia];
        const TriangleRef& rb = tb.refs[ib];
        const DrawBatch& x = ba[ra.batch];
        const DrawBatch& y = bb[rb.batch];
        return ra.role == rb.role && x.clipped == y.clipped && (!x.clipped || x.clip == y.clip) &&
               std::memcmp(&va[ra.vertex], &vb[rb.vertex], 3 * sizeof(Vertex)) == 0;
      };
      std::uint32_t i = 0;
      while (i < n && same(a0 + i, b0 + i)) ++i;
      std::uint32_t k = 0;
      while (i + k < n && same(a1 - 1 - k, b1 - 1 - k)) ++k;
      mask[t] = i == n && a1 - a0 == b1 - b0 ? 0 : 1;
      (*prefix)[t] = i;
      (*suffix)[t] = k;
    }
    return mask;
  }


  // Tiles where drawing `a` and drawing `b` (each on a clear picture) can leave different
  // samples. Each list is a sequence of triangles (kind, clip and vertices, in drawing order:
  // a stencil fill's fan, then its cover); the two are a common prefix P, a middle that
  // differs (X in `a`, Y in `b`) and a common suffix S. A sample no triangle of X or Y covers
  // is drawn by the same triangles of P and S in the same order in both, so only the
  // footprints of X and Y can differ. (Stencil fans are kept in X and Y: a fan that differs
  // changes which samples its cover paints.)
  struct FlatTriangle {
    const Vertex* v;
    const DrawBatch* batch;
    std::uint8_t role;
  };
  std::vector<FlatTriangle> flat_a, flat_b;  // scratch
  static void Flatten(const DrawList& list, std::vector<FlatTriangle>* out) {
    out->clear();
    const std::vector<Vertex>& v = list.vertices();
    auto add = [&](const DrawBatch& b, std::uint8_t role, int first, int count) {
      const std::size_t end = std::min(v.size(), static_cast<std::size_t>(first) + static_cast<std::size_t>(count));
      for (std::size_t i = static_cast<std::size_t>(first); i + 3 <= end; i += 3) out->push_back({&v[i], &b, role});
    };
    for (const DrawBatch& b : list.batches()) {
      if (b.kind == DrawBatch::Kind::kTriangles) {
        add(b, 0, b.first, b.count);
      } else {
        add(b, 1, b.first, b.count);
        add(b, 2, b.cover_first, b.cover_count);
      }
    }
  }
  std::vector<std::uint8_t> DiffFootprint(const DrawList& a, const DrawList& b) {
    Flatten(a, &flat_a);
    Flatten(b, &flat_b);
    auto same = [](const FlatTriangle& x, const FlatTriangle& y) {
      return x.role == y.role && x.batch->kind == y.batch->kind && x.batch->clipped == y.batch->clipped &&
             (!x.batch->clipped || x.batch->clip == y.batch->clip) &&
             std::memcmp(x.v, y.v, 3 * sizeof(Vertex)) == 0;
    };
    const std::size_t na = flat_a.size(), nb = flat_b.size(), n = std::min(na, nb);
    std::size_t p = 0;
    while (p < n && same(flat_a[p], flat_b[p])) ++p;
    std::size_t k = 0;
    while (p + k < n && same(flat_a[na - 1 - k], flat_b[nb - 1 - k])) ++k;
    std::vector<std::uint8_t> mask = EmptyMask();
    const int tx = tiles_x();
    for (const auto& [flat, end] : {std::pair{&flat_a, na - k}, std::pair{&flat_b, nb - k}}) {
      for (std::size_t i = p; i < end; ++i) {
        ForEachTileSpan((*flat)[i].v, [&](int row, int a0, int a1) {
          std::fill(mask.begin() + row * tx + a0, mask.begin() + row * tx + a1 + 1, 1);
        });
      }
    }
    return mask;
  }

  static void OrInto(const std::vector<std::uint8_t>& from, std::vector<std::uint8_t>* to) {
    for (std::size_t i = 0; i < to->size(); ++i) (*to)[i] |= from[i];
  }
  static std::int64_t Count(const std::vector<std::uint8_t>& mask) {
    return std::count(mask.begin(), mask.end(), std::uint8_t{1});
  }

  // Calls fn(rect) for rectangles covering exactly the marked tiles: horizontal runs of
  // marked tiles, merged with the run of the same columns in the row above, so a band of
  // tiles is one rectangle.
  template <typename Fn>
  void ForEachRun(const std::vector<std::uint8_t>& mask, Fn fn) const {
    ForEachRunOfCells(mask, kTile, fn);
  }
  // Same on a grid of `cell` × `cell` pixel cells.
  template <typename Fn>
  void ForEachRunOfCells(const std::vector<std::uint8_t>& mask, int cell, Fn fn) const {
    const int w = options.width_px, h = options.height_px;
    const int tx = (w + cell - 1) / cell, ty = (h + cell - 1) / cell;
    struct Run {
      int a0, a1, b0, b1;  // tiles [a0, a1) × [b0, b1)
    };
    std::vector<Run> open, next;
    auto flush = [&](const Run& r) {
      fn(ClipRect{r.a0 * cell, r.b0 * cell, std::min(w, r.a1 * cell), std::min(h, r.b1 * cell)});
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

  void BlitTiles(GLuint from, GLuint to, const std::vector<std::uint8_t>& mask) {
    ForEachRun(mask, [&](const ClipRect& r) { Blit(from, to, r); });
  }

  // The multisampled framebuffer of a cache slot, created on first use.
  GLuint BackgroundFbo(CachedBackground& b) {
    if (b.fbo != 0) return b.fbo;
    gl.GenRenderbuffers(1, &b.color);
    gl.BindRenderbuffer(GL_RENDERBUFFER, b.color);
    gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, options.msaa_samples, GL_RGBA8,
                                      options.width_px, options.height_px);
    gl.GenFramebuffers(1, &b.fbo);
    gl.BindFramebuffer(GL_FRAMEBUFFER, b.fbo);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, b.color);
    if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      throw RenderError("render: background framebuffer incomplete");
    }
    return b.fbo;
  }

  // Reads resolve_fbo into `frame`: everything, or only the marked tiles.
  void ReadBack(const std::vector<std::uint8_t>* tiles) {
    const int w = options.width_px, h = options.height_px;
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo);
    gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
    gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
    if (tiles == nullptr) {
      frame.width = w;
      frame.height = h;
      frame.rgb.resize(static_cast<std::size_t>(w) * h * 3);
      gl.ReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, frame.rgb.data());
      stats.tiles_read += tiles_x() * tiles_y();
      return;
    }
    gl.PixelStorei(GL_PACK_ROW_LENGTH, w);
    ForEachRun(*tiles, [&](const ClipRect& r) {
      gl.ReadPixels(r.x0, r.y0, r.x1 - r.x0, r.y1 - r.y0, GL_RGB, GL_UNSIGNED_BYTE,
                    frame.rgb.data() + (static_cast<std::size_t>(r.y0) * w + r.x0) * 3);
    });
    gl.PixelStorei(GL_PACK_ROW_LENGTH, 0);
    stats.tiles_read += Count(*tiles);
  }

  // Draws `scene` into `frame`.
  void Draw(const Scene& scene) {
    const int w = options.width_px, h = options.height_px;
    const ClipRect whole{0, 0, w, h};
    const Layout layout = ComputeLayout(scene, w, h);
    PaintScene(scene, layout, &background, &foreground);

    MakeCurrent();
    gl.Viewport(0, 0, w, h);
    gl.UseProgram(program);
    gl.Uniform2f(size_uniform, static_cast<float>(w), static_cast<float>(h));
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
    const bool was_in_sync = in_sync && current_background >= 0;
    in_sync = false;
    ++stats.frames;
    const std::int64_t all_tiles = static_cast<std::int64_t>(tiles_x()) * tiles_y();

    // The background of consecutive frames is usually one of a few (the world does not
    // move): its multisampled pixels are kept and copied sample for sample, which gives
    // exactly the pixels drawing it again would. Only where the last frame's foreground drew
    // (or where the last frame's background differs from this one's) must it be restored,
    // and only there and where this frame's foreground draws can the resolved picture change.
    std::optional<std::vector<std::uint8_t>> changed;  // tiles; unset: everything
    if (!backgrounds.empty()) BuildTileLists(foreground, &tiles);
    std::vector<std::uint8_t> background_changed;  // tiles; empty: none
    if (was_in_sync) {
      changed = ChangedTiles(last_foreground_list, last_tiles, foreground, tiles, &common_prefix, &common_suffix);
      last_changed_lists = *changed;
    }
    int hit = -1;
    for (std::size_t i = 0; i < backgrounds.size(); ++i) {
      if (backgrounds[i].valid && background.SameAs(backgrounds[i].list)) hit = static_cast<int>(i);
    }
    if (changed && hit != current_background) {
      const DrawList& previous = backgrounds[static_cast<std::size_t>(current_background)].list;
      background_changed =
          DiffFootprint(previous, hit >= 0 ? backgrounds[static_cast<std::size_t>(hit)].list : background);
      OrInto(background_changed, &*changed);
    }
    bool masked = false;  // the foreground is drawn only in the changed tiles
    if (hit >= 0) {
      CachedBackground& b = backgrounds[static_cast<std::size_t>(hit)];
      if (changed) {
        BlitTiles(b.fbo, msaa_fbo, *changed);
        stats.tiles_restored += Count(*changed);
        masked = true;
      } else {
        Blit(b.fbo, msaa_fbo, whole);
        stats.tiles_restored += all_tiles;
      }
      gl.BindFramebuffer(GL_FRAMEBUFFER, msaa_fbo);
      current_background = hit;
    } else {
      ++stats.backgrounds_drawn;
      const Rgba bg = palette::kBackground;
      gl.ClearColor(bg.r / 255.0f, bg.g / 255.0f, bg.b / 255.0f, 1.0f);
      gl.Clear(GL_COLOR_BUFFER_BIT);
      Submit(background);
      if (!backgrounds.empty()) {
        // The least recently used slot (an empty one first).
        std::size_t slot = 0;
        for (std::size_t i = 1; i < backgrounds.size(); ++i) {
          if (backgrounds[i].last_used < backgrounds[slot].last_used) slot = i;
        }
        CachedBackground& b = backgrounds[slot];
        b.valid = false;
        Blit(msaa_fbo, BackgroundFbo(b), whole);
        gl.BindFramebuffer(GL_FRAMEBUFFER, msaa_fbo);
        std::swap(b.list, background);
        b.valid = true;
        current_background = static_cast<int>(slot);
      }
    }
    if (current_background >= 0) backgrounds[static_cast<std::size_t>(current_background)].last_used = ++use_count;
    // The rectangles to resolve: in a masked frame the blocks under what changed, in any
    // other the changed tiles whole (everything when unset).
    const bool nothing_changed = masked && Count(*changed) == 0;
    if (masked) {
      rect_vertices.clear();
      if (!nothing_changed) AddResolveBlocks(background_changed);
    } else {
      UploadTileRects(changed ? &*changed : nullptr);
    }
    if (nothing_changed) {
      // Nothing moved: the picture is the last one.
    } else if (masked) {
      UploadTileMask(*changed);
      SelectPart(foreground, tiles, *changed);
      Submit(part_vertices, part_batches, /*masked=*/true);
    } else {
      Submit(foreground);
    }
    // Resolve and read back only the tiles that changed. Without reuse the frame is made as
    // it always was (the reference the reuse is tested against): glBlitFramebuffer
    // resolves, ResolveRects' shader does the same arithmetic in one draw for any tiles.
    if (backgrounds.empty()) {
      Blit(msaa_fbo, resolve_fbo, whole);
      gl.BindFramebuffer(GL_FRAMEBUFFER, msaa_fbo);
    } else {
      ResolveRects(0, rect_vertices.size());
    }
    if (changed) {
      stats.tiles_resolved += Count(*changed);
      ReadBack(&*changed);
    } else {
      stats.tiles_resolved += all_tiles;
      ReadBack(nullptr);
    }
    if (!backgrounds.empty()) {
      std::swap(last_foreground_list, foreground);
      std::swap(last_tiles, tiles);
    }
    const GLenum err = gl.GetError();
    if (err != GL_NO_ERROR) {
      throw RenderError("render: OpenGL error " + std::to_string(err) + " while drawing");
    }
    stencil_clean = true;
    in_sync = !backgrounds.empty();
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
  impl_->Draw(scene);
  return impl_->frame;
}

void Renderer::Render(const Scene& scene, Image* image) {
  impl_->Draw(scene);
  image->width = impl_->frame.width;
  image->height = impl_->frame.height;
  image->rgb.assign(impl_->frame.rgb.begin(), impl_->frame.rgb.end());
}

const Image& Renderer::Draw(const Scene& scene) {
  impl_->Draw(scene);
  return impl_->frame;
}

RenderStats Renderer::stats() const {
  RenderStats s = impl_->stats;
  s.tiles_per_frame = impl_->tiles_x() * impl_->tiles_y();
  return s;
}

Layout Renderer::LayoutFor(const Scene& scene) const {
  return ComputeLayout(scene, impl_->options.width_px, impl_->options.height_px);
}

int Renderer::width_px() const { return impl_->options.width_px; }
int Renderer::height_px() const { return impl_->options.height_px; }
const char* Renderer::gl_renderer() const { return impl_->renderer_name.c_str(); }

}  // namespace irslam::render
