// The final pass's render targets, in the order realtime/passes/final.py attaches them
// (OUTPUTS): the final image, then the water pixels' effect buffers, position and normal.
layout(location = 0) out vec4 out_final;
layout(location = 1) out vec4 out_reflection;
layout(location = 2) out vec4 out_refraction;
layout(location = 3) out vec4 out_absorption;
layout(location = 4) out vec4 out_position;
layout(location = 5) out vec4 out_normal;
