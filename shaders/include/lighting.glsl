// Daylight: a sun, a sky hemisphere, a ground bounce, and aerial perspective (haze).

vec3 sky_radiance(vec3 dir) {
    float up = clamp(dir.y, 0.0, 1.0);
    vec3 sky = mix(frame.horizon_colour.rgb, frame.sky_colour.rgb, pow(up, 0.45));
    // sun⁹⁰⁰ as exp(900·(sun − 1)) (the two differ by at most 0.0003, i.e. 0.009 of the
    // sun colour after the ×30) and sun¹² by multiplication: pow is exp2(log2) on a CPU
    // device, and the sky covers half the frame.
    float sun = max(dot(dir, frame.sun_dir.xyz), 0.0);
    float s3 = sun * sun * sun, s6 = s3 * s3;
    sky += frame.sun_colour.rgb * (exp(900.0 * (sun - 1.0)) * 30.0 + s6 * s6 * 0.25);
    return sky;
}

vec3 shade(vec3 albedo, vec3 n, float occlusion) {
    float ndl = max(dot(n, frame.sun_dir.xyz), 0.0);
    vec3 direct = frame.sun_colour.rgb * frame.sun_dir.w * ndl;
    // Hemisphere ambient: sky from above, green ground bounce from below.
    float h = n.y * 0.5 + 0.5;
    vec3 ambient = mix(frame.ground.rgb * 0.6, frame.sky_colour.rgb, h) * frame.sky_colour.w;
    return albedo * (direct + ambient * occlusion);
}

vec3 apply_haze(vec3 c, vec3 world) {
    float d = length(world - frame.camera_pos.xyz);
    float f = 1.0 - exp(-frame.horizon_colour.w * d);
    return mix(c, frame.horizon_colour.rgb, f);
}

uint hash_u32(uint x) {
    x ^= x >> 16; x *= 0x7feb352du; x ^= x >> 15; x *= 0x846ca68bu; x ^= x >> 16;
    return x;
}
float hash01(uint x) { return float(hash_u32(x) >> 8) * (1.0 / 16777216.0); }
