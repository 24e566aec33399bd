// The OpenGL and OSMesa entry points the renderer uses, loaded from libOSMesa on first use.
//
// Why not link libOSMesa: it brings Mesa's llvmpipe and with it libLLVM, and the dynamic loader
// spent ~70 ms relocating them at the start of every ofnsim process, whether it rendered or not
// (`perf record ofnsim --help`: 44 % of the samples in ld.so, 28 % in _dl_relocate_object alone). A
// sweep of short runs paid that per run. Now only a process that creates a Renderer loads the
// library (dlopen), and the renderer calls GL through the table below. The headers give the
// prototypes, so each entry has exactly the type of the function it stands for.
#pragma once

#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <string>

#include "core/error.h"

namespace ofn::render::gl {

// Every GL and OSMesa function the renderer calls; add one here before calling it.
#define OFN_GL_FUNCTIONS(X)           \
  X(glAttachShader)                   \
  X(glBindBuffer)                     \
  X(glBindFramebuffer)                \
  X(glBindRenderbuffer)               \
  X(glBindVertexArray)                \
  X(glBlendFunc)                      \
  X(glBlitFramebuffer)                \
  X(glBufferData)                     \
  X(glCheckFramebufferStatus)         \
  X(glClear)                          \
  X(glClearColor)                     \
  X(glCompileShader)                  \
  X(glCreateProgram)                  \
  X(glCreateShader)                   \
  X(glDeleteBuffers)                  \
  X(glDeleteFramebuffers)             \
  X(glDeleteProgram)                  \
  X(glDeleteRenderbuffers)            \
  X(glDeleteShader)                   \
  X(glDeleteVertexArrays)             \
  X(glDepthFunc)                      \
  X(glDepthMask)                      \
  X(glDisable)                        \
  X(glDrawArrays)                     \
  X(glDrawElements)                   \
  X(glEnable)                         \
  X(glEnableVertexAttribArray)        \
  X(glFramebufferRenderbuffer)        \
  X(glGenBuffers)                     \
  X(glGenFramebuffers)                \
  X(glGenRenderbuffers)               \
  X(glGenVertexArrays)                \
  X(glGetError)                       \
  X(glGetIntegerv)                    \
  X(glGetProgramInfoLog)              \
  X(glGetProgramiv)                   \
  X(glGetShaderInfoLog)               \
  X(glGetShaderiv)                    \
  X(glGetString)                      \
  X(glGetUniformLocation)             \
  X(glLinkProgram)                    \
  X(glPixelStorei)                    \
  X(glPolygonOffset)                  \
  X(glReadPixels)                     \
  X(glRenderbufferStorageMultisample) \
  X(glShaderSource)                   \
  X(glUniform1f)                      \
  X(glUniform1i)                      \
  X(glUniform2f)                      \
  X(glUniform3fv)                     \
  X(glUniform4fv)                     \
  X(glUniformMatrix3fv)               \
  X(glUniformMatrix4fv)               \
  X(glUseProgram)                     \
  X(glVertexAttribPointer)            \
  X(glViewport)                       \
  X(OSMesaCreateContextAttribs)       \
  X(OSMesaMakeCurrent)                \
  X(OSMesaDestroyContext)

struct Api {
#define OFN_GL_DECLARE(f) decltype(&::f) f = nullptr;
  OFN_GL_FUNCTIONS(OFN_GL_DECLARE)
#undef OFN_GL_DECLARE
};

namespace detail {
inline Api& table() {
  static Api a;  // constant-initialised (all null): no guard, no order-of-initialisation issue
  return a;
}
}  // namespace detail

/// Loads libOSMesa (once per process; thread-safe) and fills the table. Fails when the library or
/// one of its functions cannot be found. The library is taken
/// from the environment variable OFN_OSMESA_LIBRARY if it is set, else libOSMesa.so.8 (Debian's
/// libosmesa6), else libOSMesa.so.
core::Status load();

/// The table; its entries are valid once load() has succeeded (Renderer::create ensures it).
inline const Api& fns() {
  return detail::table();
}

}  // namespace ofn::render::gl
