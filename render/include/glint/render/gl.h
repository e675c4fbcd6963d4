#pragma once
// OpenGL 4.5 core prototypes, resolved by linking glvnd's libOpenGL (no loader library: a
// loader that only knows GLX would not work under EGL).

#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/glcorearb.h>
