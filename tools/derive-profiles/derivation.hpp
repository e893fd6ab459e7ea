#pragma once
// Derivation of IPG transition matrices from published LTE-V2X mode 4 packet
// delivery ratios, through an explicit hidden Markov model (HMM) of the
// per-slot outcome of one directed link. Everything is exact linear algebra
// on small matrices (no Monte Carlo); see profiles/README.md for the model.
//
// The arithmetic is written as plain loops in a fixed order (no SIMD-dependent
// reductions) so that the generated files are bit-for-bit the same in Debug,
// Release and sanitizer builds.
#include <Eigen/Dense>
#include <array>
#include <string_view>
#include <vector>

namespace platoon::profiles {

// IPG states g = 1..10 (gap of g x 100 ms), index g-1.
inline constexpr int kGapStates = 10;
// Transmission slot: the ideal BSM period.
inline constexpr int kSlotMs = 100;

enum class Density { Low, Medium, High };
inline constexpr std::array<Density, 3> kDensities{Density::Low, Density::Medium, Density::High};

double density_veh_per_m(Density density);
std::string_view density_label(Density density);  // "low", "medium", "high"

// ------------------------------------------------------------ published data --
// PDR vs distance, Gonzalez-Martin et al., IEEE TVT 2019 (arXiv 1807.06508),
// 190 B, 20 dBm, 4 subchannels, 10 Hz, as tabulated in DESIGN.md section 4.
inline constexpr std::array<double, 6> kTableDistancesM{50, 100, 200, 300, 400, 500};
const std::array<double, 6>& published_pdr(Density density);
// Below-sensing/propagation loss at 0.1 veh/m at the same distances.
inline constexpr std::array<double, 6> kBelowSensingLow{0.0, 0.0, 0.0, 0.0, 0.169, 0.594};

// ------------------------------------------------------------- parameters --
struct ModelParameters {
  // Half-duplex loss per packet (all distances, all densities).
  double half_duplex = 0.008;
  // Mean length, in transmissions, of a conflict episode: the mean
  // semi-persistent reselection period (counter uniform on 5..15).
  double mean_conflict_tx = 10.0;
  // Probability that a packet sent while its link is in conflict is lost
  // (half duplex always, a co-channel collision unless captured). 1 makes a
  // delivery reveal the clear state, which turns a Base link's IPG sequence
  // into a renewal process (identical TPM rows).
  double conflict_loss = 0.5;
  // SAE J2945/1 congestion control: N_s = density x 2 x range, B vehicles.
  double cc_range_m = 100.0;
  double cc_vehicles_b = 25.0;
  // Tabulated distances: step, step*2, ..., up to max (inclusive).
  double distance_step_m = 25.0;
  double distance_max_m = 700.0;

  friend bool operator==(const ModelParameters&, const ModelParameters&) = default;
};

// Throws std::invalid_argument naming the offending parameter.
void validate(const ModelParameters& params);

// ----------------------------------------------------- per-packet loss law --
// PDR of the published table at `distance_m`: linear between the tabulated
// distances, the 50 m value below 50 m, and beyond 500 m the log-linear
// extrapolation PDR(500) * (PDR(500)/PDR(400))^((d-500)/100).
double interpolated_pdr(Density density, double distance_m);

// Disjoint per-packet loss causes; their sum is 1 - PDR.
struct LossBreakdown {
  double half_duplex = 0.0;
  double collision = 0.0;
  double below_sensing = 0.0;
  double conflict() const { return half_duplex + collision; }
  double pdr() const { return 1.0 - half_duplex - collision - below_sensing; }
};

// Below-sensing/propagation loss (density independent, taken from 0.1 veh/m):
// linear between the tabulated values up to 500 m; beyond, the 0.1 veh/m
// collision share among packets not lost to half duplex or sensing is held
// at its 500 m value and the rest of the extrapolated loss is below sensing.
double below_sensing(double distance_m, const ModelParameters& params);

// Loss split at a distance for one density and transmit interval: h fixed,
// s from below_sensing(), collisions = 1 - PDR - h - s (clamped >= 0),
// scaled by kSlotMs / itt_ms (channel load under congestion control).
LossBreakdown loss_breakdown(Density density, double distance_m, int itt_ms,
                             const ModelParameters& params);

// ----------------------------------------------------- congestion control --
// Vehicles within cc_range_m (both directions) in steady state.
double sensed_vehicles(Density density, const ModelParameters& params);
// ITT = min(600, 100 * max(1, N_s / B)) ms, rounded to whole milliseconds.
int congestion_itt_ms(double sensed_vehicles, const ModelParameters& params);
// Transmit pattern over one period of slots: slot k transmits iff
// floor((k+1)*100/ITT) > floor(k*100/ITT). Period = ITT / gcd(ITT, 100).
std::vector<bool> transmit_pattern(int itt_ms);

// ------------------------------------------------------ hidden link model --
// Hidden state per slot: (phase of the transmit pattern, clear/conflict).
// Index = 2 * phase + z, z = 0 clear, z = 1 conflict. The conflict chain
// steps once per transmission (on entering a transmit slot).
struct LinkHmm {
  Eigen::MatrixXd transition;  // Q, row-stochastic
  Eigen::VectorXd delivery;    // d: delivery probability in each state (0 if no tx)
  Eigen::VectorXd stationary;  // pi_h
  int period_slots = 1;
  int transmissions_per_period = 1;
  double conflict_share = 0.0;     // stationary Pr(conflict) per transmission
  double per_packet_pdr = 0.0;     // Pr(delivered | transmitted)
  double per_slot_delivery = 0.0;  // pi_h . d
};

LinkHmm build_link_hmm(const LossBreakdown& loss, int itt_ms, const ModelParameters& params);

// Pr(G = g) for g = 1..max_gap (element g-1) after a delivery in stationarity
// (Palm law); un-truncated, so the elements sum to Pr(G <= max_gap).
Eigen::VectorXd gap_marginal(const LinkHmm& hmm, int max_gap);
// Pr(G_m = g, G_{m+1} = g') for g, g' = 1..max_gap, un-truncated.
Eigen::MatrixXd gap_pair_law(const LinkHmm& hmm, int max_gap);
// E[G] from the HMM, solving (I - E) x = 1 (no truncation); equals 1 / pi_h.d.
double mean_gap_untruncated(const LinkHmm& hmm);

struct DerivedTpm {
  Eigen::MatrixXd tpm;       // kGapStates x kGapStates, rows renormalised over 1..10
  std::vector<bool> occurs;  // row g-1: Pr(G = g) > 0 (else the marginal law)
  Eigen::VectorXd marginal;  // Pr(G = g | G <= 10), the fallback row
  double tail_mass = 0.0;    // Pr(G > 10) of the un-truncated gap law
};
DerivedTpm derive_tpm(const LinkHmm& hmm);

// ------------------------------------------------------- chain utilities --
// Stationary law of an irreducible-up-to-transients chain (Gaussian
// elimination with partial pivoting); throws if it is not unique.
Eigen::VectorXd stationary_law(const Eigen::MatrixXd& p);
// Number of closed communicating classes (1 <=> unique stationary law).
int closed_class_count(const Eigen::MatrixXd& p, double eps = 0.0);
// E_mu[g] with g = index + 1.
double mean_gap(const Eigen::VectorXd& law);

}  // namespace platoon::profiles
