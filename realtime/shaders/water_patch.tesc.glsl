#version 450 core
// Water, tessellation path: one uniform level for every edge and the interior.
layout(vertices = 4) out;
uniform float tessellation_level;
in vec2 c_xz[];
out vec2 e_xz[];

void main() {
    e_xz[gl_InvocationID] = c_xz[gl_InvocationID];
    if (gl_InvocationID == 0) {
        for (int i = 0; i < 4; ++i) gl_TessLevelOuter[i] = tessellation_level;
        gl_TessLevelInner[0] = tessellation_level;
        gl_TessLevelInner[1] = tessellation_level;
    }
}
