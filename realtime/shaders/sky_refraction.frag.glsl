#version 450 core
// The refraction pass's targets where no solid is seen: the sky's radiance (alpha 0) and
// empty straight-ray buffers, the values the targets were once cleared to.
uniform vec3 sky_radiance;
layout(location = 0) out vec4 out_colour;
layout(location = 1) out vec4 out_aux;
layout(location = 2) out vec4 out_position;
layout(location = 3) out vec4 out_normal;

void main() {
    out_colour = vec4(sky_radiance, 0.0);
    out_aux = vec4(0.0);
    out_position = vec4(0.0);
    out_normal = vec4(0.0);
}
