#pragma once
// The free-fall rule every fall of a motion follows, in 2D and in 3D (docs/locomotion.md,
// "Deeper drops"; docs/route3d.md, "3D falls at g"): a body let go from rest falls
// h = g t^2 / 2, one frame every 1/fps, so frame k of a fall lies fallenAfter(k / fps) below
// where it let go. The contract's continuity check (no joint more than 0.10 m a frame) bounds
// how long a fall a rate can show: a fall longer than longestFall(fps) needs a higher rate,
// and fallRate says which.
//
// Units: metres, seconds, frames per second. Pure functions; nothing here throws.

namespace clamber {

constexpr double kGravity = 9.81;  // [m/s^2]
// A fall's frames are kept as they are (never resampled), so they may come this close to
// verify's 0.10 m a frame [m].
constexpr double kMaxFallFrameMotion = 0.099;

// How far a body falls from rest in `seconds`: g t^2 / 2 [m].
double fallenAfter(double seconds);

// The longest fall from rest whose frames, one per 1/fps under gravity, each move a point by
// at most kMaxFallFrameMotion: every frame's drop grows by g/fps^2, and the landing frame
// covers only the rest of the way (0.54 m at 30 fps, 1.87 m at 60 fps) [m].
double longestFall(double fps);

// The least rate, `from` or `from` plus a whole number of `sceneFps`, up to 240 fps, whose
// longestFall covers `height` with `margin` to spare (a fall that also drifts sideways, or
// whose frames end on a landing); 0 when none does [1/s].
double fallRate(double height, double sceneFps, double from, double margin = 0.03);

}  // namespace clamber
