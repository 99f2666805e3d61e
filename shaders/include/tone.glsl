// The tone map's arithmetic: exposure and Narkowicz's fit of ACES, to a display value the
// 8-bit sRGB target (gpu::kToneFormat) encodes as it stores it — the sRGB transfer function
// applied by the store, not by a pow() per channel here (2-7 ms of a 1280×720 frame on
// lavapipe). The same arithmetic as image::to_srgb8 on the host: codes agree to within one
// step where the two encoders round apart. Used by the tone map pass (tone.frag) and, with
// SYLVA_TONE, by the forest pass's own fragments when it writes the 8-bit target itself
// (gpu::Config::tone).
float filmic(float x) { return x * (2.51 * x + 0.03) / (x * (2.43 * x + 0.59) + 0.14); }

float tone_display(float linear, float exposure) {
    if (isnan(linear)) return 0.0;
    if (isinf(linear)) return linear > 0.0 ? 1.0 : 0.0;
    return clamp(filmic(max(linear * exposure, 0.0)), 0.0, 1.0);
}
