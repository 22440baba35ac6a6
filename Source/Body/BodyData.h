// FatigueIK: published numbers behind the default human (DefaultHuman.cxx). Every table
// names its source; Documentation/Model.md lists them again with the choices made.
#pragma once

#include <Eigen/Core>

namespace fik {

/// One segment of de Leva (1996), Table 4: longitudinal length (m, reference subject), mass as
/// a fraction of body mass, CoM as a fraction of the length from the first landmark, radii of
/// gyration as fractions of the length about the sagittal, transverse and longitudinal axes.
struct DeLevaSegment
{
  double length;
  double massFraction;
  double comFraction;
  double rSagittal;
  double rTransverse;
  double rLongitudinal;
};

/// de Leva (1996) Table 4 for one sex: the reference subject's stature and mass and the ten
/// segments the default human is built from (lengths scaled by H / stature, masses as fractions
/// of the body mass M).
struct DeLevaTable
{
  double stature;            ///< m, de Leva's reference subject
  double referenceMass;      ///< kg, de Leva's reference subject
  DeLevaSegment head;        ///< vertex - mid-gonion (mass of head and neck)
  DeLevaSegment upperTrunk;  ///< suprasternale - xiphoid
  DeLevaSegment middleTrunk; ///< xiphoid - omphalion
  DeLevaSegment lowerTrunk;  ///< omphalion - mid-hip (joint centres)
  DeLevaSegment upperArm;    ///< shoulder - elbow joint centres
  DeLevaSegment forearm;     ///< elbow - wrist joint centres
  DeLevaSegment hand;        ///< wrist joint centre - 3rd metacarpale
  DeLevaSegment thigh;       ///< hip - knee joint centres
  DeLevaSegment shank;       ///< knee joint centre - lateral malleolus
  DeLevaSegment foot;        ///< heel - toe tip
};

inline constexpr const char* kDeLevaSource =
  "de Leva P. (1996) Adjustments to Zatsiorsky-Seluyanov's segment inertia parameters. "
  "J. Biomech. 29(9):1223-1230, Table 4";

// de Leva (1996) Table 4, males: 73.0 kg, 1.741 m.
inline constexpr DeLevaTable kDeLevaMale{
  1.741,
  73.0,
  { 0.2033, 0.0694, 0.5976, 0.362, 0.376, 0.312 },
  { 0.1707, 0.1596, 0.2999, 0.716, 0.454, 0.659 },
  { 0.2155, 0.1633, 0.4502, 0.482, 0.383, 0.468 },
  { 0.1457, 0.1117, 0.6115, 0.615, 0.551, 0.587 },
  { 0.2817, 0.0271, 0.5772, 0.285, 0.269, 0.158 },
  { 0.2689, 0.0162, 0.4574, 0.276, 0.265, 0.121 },
  { 0.0862, 0.0061, 0.7900, 0.628, 0.513, 0.401 },
  { 0.4222, 0.1416, 0.4095, 0.329, 0.329, 0.149 },
  { 0.4340, 0.0433, 0.4459, 0.255, 0.249, 0.103 },
  { 0.2581, 0.0137, 0.4415, 0.257, 0.245, 0.124 },
};

// de Leva (1996) Table 4, females: 61.9 kg, 1.735 m.
inline constexpr DeLevaTable kDeLevaFemale{
  1.735,
  61.9,
  { 0.2002, 0.0668, 0.5894, 0.330, 0.359, 0.318 },
  { 0.1425, 0.1545, 0.2077, 0.746, 0.502, 0.718 },
  { 0.2053, 0.1465, 0.4512, 0.433, 0.354, 0.415 },
  { 0.1815, 0.1247, 0.4920, 0.433, 0.402, 0.444 },
  { 0.2751, 0.0255, 0.5754, 0.278, 0.260, 0.148 },
  { 0.2643, 0.0138, 0.4559, 0.261, 0.257, 0.094 },
  { 0.0780, 0.0056, 0.7474, 0.531, 0.454, 0.335 },
  { 0.3685, 0.1478, 0.3612, 0.369, 0.364, 0.162 },
  { 0.4323, 0.0481, 0.4416, 0.271, 0.267, 0.093 },
  { 0.2283, 0.0129, 0.4014, 0.299, 0.279, 0.139 },
};

inline constexpr const char* kWinterSource =
  "Drillis R., Contini R. (1966) Body segment parameters. Tech. Rep. 1166-03, New York "
  "University; as reproduced in Winter D.A. (2009) Biomechanics and Motor Control of Human "
  "Movement, 4th ed., Fig. 4.1";

// Drillis & Contini (1966) proportions of stature (Winter 2009, Fig. 4.1), used where de Leva
// gives no landmark height or breadth.
inline constexpr double kAnkleHeightRatio = 0.039;    ///< ankle joint centre above the floor
inline constexpr double kShoulderHeightRatio = 0.818; ///< shoulder joint centre
inline constexpr double kHandLengthRatio = 0.108;     ///< wrist to tip of the middle finger
inline constexpr double kFootWidthRatio = 0.055;      ///< foot breadth
inline constexpr double kEyeHeightRatio = 0.936;      ///< eye height
/// Half the distance between the shoulder joint centres: the shoulder breadth 0.259 H of
/// Drillis & Contini less the acromion-to-joint-centre depth on each side (about 0.027 H).
inline constexpr double kShoulderHalfWidthRatio = 0.1025;
/// Half the distance between the hip joint centres (the centres are about 0.1 H apart:
/// 175 mm for 1.75 m, within the 170-180 mm usually measured in men; engineering choice).
inline constexpr double kHipHalfWidthRatio = 0.05;
/// Sternoclavicular joints lateral of the midline.
inline constexpr double kSternoclavicularHalfWidthRatio = 0.012;
/// Eyes in front of the head's longitudinal axis.
inline constexpr double kEyeForwardRatio = 0.045;
/// Grip centre palmar of the 3rd metacarpal head (about the radius of a 30 mm handle).
inline constexpr double kGripPalmarRatio = 0.0086;
/// Heel behind the ankle joint centre, as a fraction of the foot length.
inline constexpr double kHeelBehindAnkleFraction = 0.22;

/// Strength of one half-joint in kDofSpecs: a maximum voluntary torque (N·m at de Leva's
/// reference subject) and its citation. buildDefaultHuman scales it by (M / reference mass)
/// (H / reference stature); it is 0 and unused where an Anderson curve (kAnderson) applies.
struct StrengthSpec
{
  double torque; ///< N·m, for the sex's reference subject of de Leva (scaled by M·H)
  const char* source;
};

/// One DOF of the default human, given for the right side (the left mirrors it).
struct DofSpec
{
  const char* joint; ///< joint key: "shoulder", "vl5", ...
  const char* name;  ///< DOF name without the side prefix
  bool sided;
  Eigen::Vector3d axis;       ///< right side, in the zero posture
  const char* positiveMotion; ///< anatomical name of q > 0
  const char* negativeMotion;
  double positiveLimitDeg; ///< range of motion in the positive direction (degrees)
  double negativeLimitDeg; ///< range of motion in the negative direction (degrees)
  const char* group;       ///< fatigue-parameter group
  StrengthSpec positiveMale, negativeMale;
};

} // namespace fik

namespace fik {

inline constexpr const char* kRomSource =
  "upper limb: AAOS (1965) as tabulated in Norkin & White, Measurement of Joint Motion, "
  "Table A.1; lower limb: 38 CFR 4.71 Plates I-II (US VA) and Merck Manual; lumbar: Troke et "
  "al. (2005) Man. Ther. 10:198; cervical: Castori (2012) ISRN Dermatol. 751768, Table 8; "
  "sternoclavicular: Neumann, Kinesiology of the Musculoskeletal System. Per-joint choices: "
  "Documentation/Model.md";
inline constexpr const char* kStrengthSource =
  "hip, knee, ankle flexion/extension: Anderson, Madigan & Nussbaum (2007) J. Biomech. "
  "40:3105, Table 3 (young adults); others per half-joint, see Documentation/Model.md";

// Strength sources, one per half-joint (see Documentation/Model.md for the derivations).
inline constexpr const char* kSrcDelp =
  "Delp, Grierson & Buchanan (1996) J. Biomech. 29:1371 (males)";
inline constexpr const char* kSrcNeck = "Ann. Biomed. Eng. (2014) doi:10.1007/s10439-014-1046-0, "
                                        "3-D maximum isometric neck strength (males)";
inline constexpr const char* kSrcStobbe =
  "Stobbe (1982) as tabulated in Chaffin, Andersson & Martin, Occupational Biomechanics "
  "(values not re-checked against the book)";
inline constexpr const char* kSrcGymnast75 =
  "0.75 x the elite-gymnast set of Jackson (2010) / Kentel et al. (2011) J. Appl. Biomech. "
  "27:345; 0.75 is the median average/elite ratio over the joints where both are known";
inline constexpr const char* kSrcEstimate =
  "no population data found: engineering estimate, see Documentation/Model.md";
inline constexpr const char* kSrcFemaleRatio =
  "female: male value x 0.56 (Stobbe 1982 female/male ratio for elbow flexion/extension)";
inline constexpr const char* kSrcAnderson =
  "Anderson, Madigan & Nussbaum (2007) J. Biomech. 40:3105, Table 3, young adults: "
  "C1 m g H cos(C2 (q - C3)), floored at 0.25 C1 m g H";

/// Rest posture: relaxed standing, arms hanging with the elbows slightly flexed (the zero
/// posture's straight elbow is both a singular configuration and a joint limit, a poor start
/// for reaching).
inline constexpr double kRestElbowFlexionDeg = 10.0;
/// Quiet stance (Documentation/Validation.md, "Quiet stance"): the shank leans forward over the
/// flat foot, the knee is slightly flexed and the thigh near vertical, the trunk upright
/// (ankle dorsiflexion = knee flexion - hip flexion keeps the foot flat). Woodhull, Maltrud &
/// Mello (1985) Eur. J. Appl. Physiol. 54:109 measured the knee 3.8 (SD 2.0) cm and the hip
/// 6.2 (1.3) cm in front of the ankle, the gravity line 1.4 (1.1) cm in front of the knee; with
/// these angles the default male has the knee 4.9 cm, the hip 6.0 cm and the centre of mass
/// 5.8 cm in front of the ankle (4.7-5.8 cm measured: Front. Physiol. 2019, 10:625), so the
/// plantarflexors carry the stance as postural EMG shows (Okada & Fujiwara 1984). Every other
/// DOF rests at zero.
inline constexpr double kRestAnkleDorsiflexionDeg = 6.5;
inline constexpr double kRestKneeFlexionDeg = 5.0;
inline constexpr double kRestHipFlexionDeg = -1.5;

/// Female strengths where only male data exist: the Stobbe (1982) female/male ratio.
inline constexpr double kFemaleStrengthRatio = 0.56;

// Axes (right side; see Model.h for frames). Positive rotation names the first motion.
//  spine/neck: flexion about -z, lateral bending to the right about +x, rotation to the left
//  about +y. Limbs: flexion about +z (knee: -z), abduction about -x, internal rotation about +y.
// Strengths (N·m) are for de Leva's male reference subject; female values are the male ones
// times kFemaleStrengthRatio unless the DofSpec gives its own. Hip, knee and ankle flexion and
// extension use Anderson et al. (2007) curves instead (kAnderson below; their entries here
// are 0 and unused).
inline const DofSpec kDofSpecs[] = {
  // joint, name, sided, axis, +motion, -motion, +limit, -limit (deg), group, M+, M-
  { "vl5",
    "vl5_flexion",
    false,
    { 0, 0, -1 },
    "flexion",
    "extension",
    60,
    20,
    "trunk",
    { 200, kSrcStobbe },
    { 330, kSrcStobbe } },
  { "vl5",
    "vl5_lateral_bending",
    false,
    { 1, 0, 0 },
    "right_bending",
    "left_bending",
    25,
    25,
    "trunk",
    { 145, kSrcStobbe },
    { 145, kSrcStobbe } },
  { "vl5",
    "vl5_rotation",
    false,
    { 0, 1, 0 },
    "left_rotation",
    "right_rotation",
    7,
    7,
    "trunk",
    { 70, kSrcEstimate },
    { 70, kSrcEstimate } },
  { "vt10",
    "vt10_flexion",
    false,
    { 0, 0, -1 },
    "flexion",
    "extension",
    20,
    10,
    "trunk",
    { 200, kSrcStobbe },
    { 330, kSrcStobbe } },
  { "vt10",
    "vt10_lateral_bending",
    false,
    { 1, 0, 0 },
    "right_bending",
    "left_bending",
    10,
    10,
    "trunk",
    { 145, kSrcStobbe },
    { 145, kSrcStobbe } },
  { "vt10",
    "vt10_rotation",
    false,
    { 0, 1, 0 },
    "left_rotation",
    "right_rotation",
    35,
    35,
    "trunk",
    { 70, kSrcEstimate },
    { 70, kSrcEstimate } },
  { "vc7",
    "vc7_flexion",
    false,
    { 0, 0, -1 },
    "flexion",
    "extension",
    35,
    30,
    "neck",
    { 30, kSrcNeck },
    { 51, kSrcNeck } },
  { "vc7",
    "vc7_lateral_bending",
    false,
    { 1, 0, 0 },
    "right_bending",
    "left_bending",
    45,
    45,
    "neck",
    { 32, kSrcNeck },
    { 32, kSrcNeck } },
  { "vc7",
    "vc7_rotation",
    false,
    { 0, 1, 0 },
    "left_rotation",
    "right_rotation",
    30,
    30,
    "neck",
    { 13, kSrcNeck },
    { 13, kSrcNeck } },
  { "skullbase",
    "skullbase_flexion",
    false,
    { 0, 0, -1 },
    "flexion",
    "extension",
    10,
    15,
    "neck",
    { 30, kSrcNeck },
    { 51, kSrcNeck } },
  { "skullbase",
    "skullbase_rotation",
    false,
    { 0, 1, 0 },
    "left_rotation",
    "right_rotation",
    40,
    40,
    "neck",
    { 13, kSrcNeck },
    { 13, kSrcNeck } },
  { "sternoclavicular",
    "sternoclavicular_protraction",
    true,
    { 0, 1, 0 },
    "protraction",
    "retraction",
    15,
    30,
    "shoulder",
    { 68, kSrcEstimate },
    { 68, kSrcEstimate } },
  { "sternoclavicular",
    "sternoclavicular_elevation",
    true,
    { -1, 0, 0 },
    "elevation",
    "depression",
    45,
    10,
    "shoulder",
    { 68, kSrcEstimate },
    { 68, kSrcEstimate } },
  { "shoulder",
    "shoulder_flexion",
    true,
    { 0, 0, 1 },
    "flexion",
    "extension",
    180,
    60,
    "shoulder",
    { 68, kSrcGymnast75 },
    { 96, kSrcGymnast75 } },
  { "shoulder",
    "shoulder_abduction",
    true,
    { -1, 0, 0 },
    "abduction",
    "adduction",
    180,
    45,
    "shoulder",
    { 71, kSrcGymnast75 },
    { 96, kSrcGymnast75 } },
  { "shoulder",
    "shoulder_rotation",
    true,
    { 0, 1, 0 },
    "internal_rotation",
    "external_rotation",
    70,
    90,
    "shoulder",
    { 38, kSrcGymnast75 },
    { 33, kSrcGymnast75 } },
  { "elbow",
    "elbow_flexion",
    true,
    { 0, 0, 1 },
    "flexion",
    "extension",
    150,
    0,
    "elbow",
    { 77, kSrcStobbe },
    { 46, kSrcStobbe } },
  { "elbow",
    "elbow_pronation",
    true,
    { 0, 1, 0 },
    "pronation",
    "supination",
    80,
    80,
    "elbow",
    { 9.8, kSrcGymnast75 },
    { 10.1, kSrcGymnast75 } },
  { "wrist",
    "wrist_flexion",
    true,
    { 1, 0, 0 },
    "flexion",
    "extension",
    80,
    70,
    "hand",
    { 12.2, kSrcDelp },
    { 7.1, kSrcDelp } },
  { "wrist",
    "wrist_deviation",
    true,
    { 0, 0, 1 },
    "radial_deviation",
    "ulnar_deviation",
    20,
    30,
    "hand",
    { 11.0, kSrcDelp },
    { 9.5, kSrcDelp } },
  { "hip",
    "hip_flexion",
    true,
    { 0, 0, 1 },
    "flexion",
    "extension",
    125,
    30,
    "hip",
    { 0, kSrcAnderson },
    { 0, kSrcAnderson } },
  { "hip",
    "hip_abduction",
    true,
    { -1, 0, 0 },
    "abduction",
    "adduction",
    45,
    25,
    "hip",
    { 110, kSrcEstimate },
    { 100, kSrcEstimate } },
  { "hip",
    "hip_rotation",
    true,
    { 0, 1, 0 },
    "internal_rotation",
    "external_rotation",
    40,
    60,
    "hip",
    { 45, kSrcEstimate },
    { 50, kSrcEstimate } },
  { "knee",
    "knee_flexion",
    true,
    { 0, 0, -1 },
    "flexion",
    "extension",
    140,
    5,
    "knee",
    { 0, kSrcAnderson },
    { 0, kSrcAnderson } },
  { "ankle",
    "ankle_dorsiflexion",
    true,
    { 0, 0, 1 },
    "dorsiflexion",
    "plantarflexion",
    // Dorsiflexion under body weight, the range a standing person uses in a squat: the
    // weight-bearing lunge test's tibial inclination, commonly 30-38 degrees in healthy adults
    // and more than twice the non-weight-bearing 20 of AAOS (secondary sources; Model.md).
    35,
    45,
    "ankle",
    { 0, kSrcAnderson },
    { 0, kSrcAnderson } },
  { "ankle",
    "ankle_inversion",
    true,
    { 1, 0, 0 },
    "inversion",
    "eversion",
    35,
    25,
    "ankle",
    { 30, kSrcEstimate },
    { 25, kSrcEstimate } },
};

/// Anderson et al. (2007) Table 3, young adults (18-25 y): T = C1 m g H cos(C2 (q - C3)),
/// q in rad with hip and knee flexion and ankle dorsiflexion positive (the model's own signs).
struct AndersonCurve
{
  const char* dof; ///< DOF name without side
  bool positive;   ///< which half-joint: the DOF's positive direction?
  double male[3];  ///< C1, C2, C3
  double female[3];
};
inline constexpr AndersonCurve kAnderson[] = {
  { "hip_flexion", false, { 0.161, 0.958, 0.932 }, { 0.181, 0.697, 1.242 } },  // hip extension
  { "hip_flexion", true, { 0.113, 0.738, -0.214 }, { 0.127, 0.650, -0.350 } }, // hip flexion
  { "knee_flexion", false, { 0.163, 1.258, 1.133 }, { 0.159, 1.187, 1.274 } }, // knee extension
  { "knee_flexion", true, { 0.087, 0.869, 0.522 }, { 0.080, 0.873, 0.635 } },  // knee flexion
  { "ankle_dorsiflexion",
    false,
    { 0.095, 1.391, 0.408 },
    { 0.104, 1.399, 0.424 } }, // plantarflexion
  { "ankle_dorsiflexion",
    true,
    { 0.033, 1.510, -0.187 },
    { 0.027, 1.079, -0.302 } }, // dorsiflexion
};
/// Strength floor of the Anderson curves, as a fraction of their peak, so that a target load
/// stays finite far from the optimal angle.
inline constexpr double kAndersonFloor = 0.25;
inline constexpr double kGravity = 9.81; ///< m/s², the value Anderson et al. normalised with

} // namespace fik
