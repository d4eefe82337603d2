#pragma once
// Reading and writing profile point files (docs/geometry.md, "Profile files").
//
// PLAIN TEXT (".txt", ".dat", ".csv", anything not listed below): one point per line, two numbers y z (whitespace or
// comma separated; further columns ignored); '#' starts a comment. Optional header lines of the form
//     #@ key = value
// describe the file (the options of ProfileReadOptions override them):
//     kind        = wheel | rail
//     units       = mm | m                       (default mm)
//     z           = up | down                    (direction of increasing z; wheels: "down" = increasing radius)
//     inside      = -y | +y                      (direction of the track centre: a wheel's flange side, a rail's gauge
//                                                 side; default -y)
//     taping_line = <y>   (wheel: y of the nominal rolling circle, file units; default flange_back + 70 mm)
//     flange_back = <y>   (wheel: y of the flange back face, file units; default the innermost point)
//     flange      = required | none              (wheel: whether a flange must be present; default required)
//     name, source, licence = free text          (kept in the profile and copied to outputs)
// SIMPACK (".prw" wheel, ".prr" rail): header.begin/end (type 0 rail, 1 wheel), spline.begin/end with
//     units.len.f (file length unit per metre), mirror.y, mirror.z, shift.y, shift.z, bound.y/z.min/max, and the
//     point.begin ... point.end list; '!' starts a comment. No official public specification was found: the keys
//     are interpreted as the comments in public example files describe them (CONTACT testbank, Apache-2.0), and the
//     orientation after mirroring is taken as z down, track centre towards -y, taping line at y = 0 (as in the
//     Manchester-benchmark files). "rotate" other than 0 is refused (its sense is not documented).
// MINIPROF (".ban" rail, ".whl" wheel): there is NO public format specification (Greenwood MiniProf). The reader
//     skips key=value and text header lines and reads the rows of >= 2 numbers (a leading '"' on a row is
//     ignored); the orientation must be given as options (z, inside), since public examples differ.
//
// Every file is checked: enough points (>= 10), finite values, points in order along the profile (either direction),
// no duplicate points, no self-intersection, no turning back (the profile must be a function z(y)), a plausible
// width (a guard against wrong units), and a flange on a wheel unless `flange = none`. End segments steeper than
// max_end_slope_deg are trimmed (the back face of a flange, the bottom of a gauge face; never reached by a contact).
// A bad file throws InputError naming the file, the line and the value.

#include <filesystem>
#include <optional>
#include <string>

#include "wheelset/profile/profile.hpp"

namespace wheelset::io {

using profile::Profile;
using profile::ProfileKind;
using profile::ProfilePoint;

struct ProfileReadOptions {
  std::optional<ProfileKind> kind;        ///< wheel or rail (required unless the header or extension says)
  std::optional<std::string> units;       ///< "mm" or "m"
  std::optional<bool> z_up;               ///< true: z increases upwards
  std::optional<int> inside;              ///< -1: track centre towards -y in the file; +1: towards +y
  std::optional<double> taping_line;      ///< wheel: y of the taping line [file units]
  std::optional<double> flange_back;      ///< wheel: y of the flange back face [file units]
  std::optional<bool> require_flange;     ///< wheel: a flange must be present (default true)
  std::optional<std::string> format;      ///< "text", "simpack" or "miniprof" (default: from the extension)
  double max_end_slope_deg = 88.0;        ///< trim end segments steeper than this [deg], in (45, 90]
  double smoothing = 0;                   ///< > 0: Reinsch smoothing spline with this point standard deviation [m]
  std::string name;                       ///< profile name (default: header name or file stem)
};

/// Reads a profile file (format by extension or options.format). Throws InputError / IoError.
Profile read_profile(const std::filesystem::path& path, const ProfileReadOptions& options = {});

/// Builds a profile from points already in the canonical frame (profile.hpp) after the checks listed above.
/// `where` names the origin of the points for messages (a file name).
Profile profile_from_points(ProfileKind kind, std::vector<ProfilePoint> points, const std::string& where,
                            const std::string& name, bool require_flange, double flange_back_t,
                            double max_end_slope_deg = 88.0, double smoothing = 0);

/// Writes a profile as a plain-text file in mm with a "#@" header (kind, units, z up, inside -y, taping line 0,
/// flange back) and the given comment lines (source, licence). Samples the curve every `step` [m] (and keeps every
/// piece end). Throws IoError.
void write_profile(const std::filesystem::path& path, const Profile& profile, const std::vector<std::string>& comments,
                   double step = 1e-4);

}  // namespace wheelset::io
