// @ts-check
// The display units without the page (node tests them, tests/js/units.test.mjs): the units chosen
// by the radio buttons, the rotor-speed box's number and whether a rotor speed lies off the
// operating line. The conversions and unit texts are the core's (`rotor_display`, `rotor_to_rpm`,
// `unit_labels`, …); units.js applies these to the page.

/** The display units passed to every core call that converts or draws.
 * @typedef {{rotor: string, freq: string, damp: string}} Units */

/** The units of the radio groups as `read` (group name → checked value, undefined if none) gives
 * them: rpm, Hz and Re p when none is checked.
 * @param {(name: string) => string | undefined} read @returns {Units} */
export const unitsFrom = (read) => ({ rotor: read("u-rotor") || "rpm", freq: read("u-freq") || "hz", damp: read("u-damp") || "re_p" });

/** The rotor-speed box's number for `shown` (the speed in the display unit): whole rpm, or rad/s to 0.1.
 * @param {number} shown @param {Units} units */
export const rpmBoxNumber = (shown, units) => (units.rotor === "rpm" ? Math.round(shown) : Number(shown.toFixed(1)));

/** Whether the rotor speed `rpm` of the fibre plot lies "above" or "below" the case's operating line
 * (rpm_min … rpm_max, 0.5 rpm of slack), or null (on it, or a case without a fibre sweep on a line).
 * @param {{rotating: boolean, has_material: boolean, aerodynamics?: boolean, rpm_min: number, rpm_max: number} | null} info
 * @param {number} rpm @returns {"above" | "below" | null} */
export function offLine(info, rpm) {
  return info && info.rotating && info.has_material && info.aerodynamics !== false
    ? (rpm > info.rpm_max + 0.5 ? "above" : rpm < info.rpm_min - 0.5 ? "below" : null) : null;
}
