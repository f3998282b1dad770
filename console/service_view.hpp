// The Service panel (issue 14): what the customer on the ground sees of the attitude — the
// beam's miss of the target (km), the EIRP loss there (dB), the polarization error (deg) and
// its mismatch loss and cross-polar discrimination, each earth station's look angles, pointing
// loss and tracking mode and whether it keeps the link. Values beyond a limit are coloured as
// the attitude limits are (yellow: kWarn, red: kAlarm); the truth column appears only for an
// instructor who toggled it on.
//   narrow rects (the kServicePanelWidth column beside the charts in the wide layout,
//   console/layout.hpp): one value a row;
//   wide rects (the narrow layout's fourth lower tab, 80 columns and more): one line for the
//   beam, one per station.
#pragma once

#include <string>

#include "console/canvas.hpp"
#include "console/service_model.hpp"

namespace tiltops::console {

// tabs: the narrow layout's tab line ("History Log Procedure [Service]"), empty for a panel
// of its own.
// stale_age_s > 0: the values are that old (a telemetry gap): dim, "?" and the age in the
// title (issue 28).
void DrawService(Canvas& canvas, const Rect& r, const ServicePanelModel& m, bool focused, const Glyphs& g,
                 const std::string& tabs = {}, double stale_age_s = 0.0);
// Everything the panel knows, one fact a line (the Enter key's record dialog).
std::string ServiceRecordText(const ServicePanelModel& m);

}  // namespace tiltops::console
