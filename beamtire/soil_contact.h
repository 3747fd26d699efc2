// The beam tyre on deformable soil (docs/soil.md): each contact element is held by the
// soil columns under a tread surface that is continuous across elements (as Chrono's SCM,
// where each soil node finds one height of the mesh above it).
//
// Spans and weights. The columns of layer j's lateral strip (within h_l / 2 of the
// layer's mid-plane; at the tread's two edges a column straddling the edge counts with
// the fraction of its width under the tread) between the rays of two circumferentially
// adjacent elements a = (i, j) and b = (i + 1, j), seen from the axis, form the span of
// a. A column at angle phi from a's ray (0 <= phi < 2 pi / N_c) takes its tread height
// from both: h_c = W_a H_a(x_c, y_c) + W_b H_b(x_c, y_c), W_a = 1 - phi N_c / (2 pi),
// W_b = 1 - W_a, H_e the height of element e's tread plane over the column centre. An
// element that is no candidate in this evaluation (its ray misses the reach, or is
// flatter than 78 degrees from the vertical) has no plane: the span's weights are
// renormalised over the elements that have one (all to the other; none: the span carries
// nothing). Spans are built on the rim pose of the last commit (before the first commit:
// of the evaluated pose, and the first commit rebuilds them on its own pose), when the
// first of their two elements is added in a step, and kept for the step whatever poses
// Newton tries.
//
// Tread plane. Element e's tread is the plane through its tip with normal e_r: over
// (x, y) it lies at z_tip + sigma . ((x, y) - xy_tip), sigma = -e_r,xy / e_r,z its slope
// (from the reference pose, as the spans); the tip moves with u and the rim pose, so the
// column's sinkage s_c = z0_c - h_c has ds_c/du_e = -W_e dH_e/du_e (dH_e/du_e = dH_du(e)).
//
// Forces by virtual work. Column c's pressure p_c (terrain/soil_law.h) acts on its area
// A_c and goes back to the elements that define its height by the same weights: element
// e's vertical normal force N_e = sum_c W_e(c) (p_c + p_v,e) A_c, p_v,e = min(R max(0,
// -v_z,e), K_e (s_c - s_p)) the viscous term of e's own tip speed (it resists sinking and
// builds up over the column's elastic compression, so it never jumps). The net sees the
// radial component, the soil node's reaction g_e = -e_r,z N_e (NodeReaction), which also
// depends on the circumferential neighbours' u: the net solve hands their current
// values over (bind_displacements) and holds them during a column's Newton.
//
// Shear. The Janosi-Hanamoto displacement j belongs to the column: each accepted step
// adds the weighted slip speed sum_e W_e v_t,e (each element's tread point relative to
// the soil, in the tread plane) times dt to every loaded column; a column that is not
// loaded at an accepted step has j reset to 0. Column c's strength A_c (c + p_c tan phi)
// (1 - exp(-j_c / K)) goes to the elements by the same weights: element e's tangential
// force is limited to the sum of its shares.
//
// State. The soil changes only in commit(): every loaded column on the yield branch
// moves its plastic sinkage to s - p / K_e (one height per column); with bulldozing the
// volume so displaced is heaped around the contact (soil_bulldozing.h).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "beamtire/beam_params.h"
#include "beamtire/parallel.h"
#include "beamtire/tread_net.h"
#include "terrain/soil_bulldozing.h"
#include "terrain/soil_grid.h"
#include "terrain/soil_law.h"

namespace bt::beamtire {

// One candidate element's geometry for this evaluation.
struct SoilElementGeom {
  int element = 0;
  Eigen::Vector3d origin_W;   // ray origin (axis point of the element's layer)
  Eigen::Vector3d e_r_W;      // ray direction (outward radial)
  Eigen::Vector3d e_theta_W;  // circumferential direction
  Eigen::Vector3d e_lat_W;    // spin axis: the layer's strip is +- h_l / 2 along it from origin_W
  bool edge_neg = false;      // the strip's side at -h_l / 2 is the tread's edge
  bool edge_pos = false;      // the strip's side at +h_l / 2 is the tread's edge
  // The same frame at the last committed pose (has_ref): footprints are built on it.
  bool has_ref = false;
  Eigen::Vector3d ref_origin_W, ref_e_r_W, ref_e_theta_W, ref_e_lat_W;
  double t_hit_m = 0.0;  // where the ray meets the undisturbed surface
  double v_z_mps = 0.0;  // vertical velocity of the element's tip point
  double v_t_mps = 0.0;  // slip speed of the tip point on the soil (in the tread plane)
};

class SoilContact final : public NodeReaction {
 public:
  SoilContact(const BeamTyreParams& p, terrain::SoilGrid& grid);

  const terrain::SoilGrid& grid() const { return grid_; }
  double bekker_b_m() const { return b_m_; }

  // Starts an evaluation: forgets the previous candidate set.
  void begin(double dt_s);
  // The next evaluation builds the spans afresh (the reference pose changed).
  void rebuild_footprints() { stale_ = true; }
  // Adds a candidate (must have e_r,z <= -0.2); returns false if it cannot bear on the
  // columns (then it is not a soil node). The three passes below for one candidate.
  bool add(const SoilElementGeom& g);

  // A batch of candidates in three passes (BeamTyre: its soil ray batch over a team):
  // - add_element(g) for each candidate, concurrently (each element at most once per
  //   batch): its own terms (slope, plane, viscous pressure); false: it cannot bear;
  // - list(g) for each bearing candidate in ray order, serially: it joins the candidate
  //   set and queues those of its two spans not yet built in this step (built from its
  //   frame: the first of a span's two elements listed in a step builds it; g must stay
  //   alive until build_spans);
  // - build_spans(t) on every thread of a team: the queued spans in blocks of
  //   kSpanBlock, each block into storage of its own, joined in queue order (the same
  //   groups and columns, in the same order, as building them one by one, which a team
  //   of one does).
  bool add_element(const SoilElementGeom& g);
  void list(const SoilElementGeom& g);
  void build_spans(const parallel::Team& t);
  // Spans per block of build_spans, prepare() and commit().
  static constexpr long kSpanBlock = 64;
  // The queued spans' blocks (build_spans runs over a team when there are several).
  long queued_span_blocks() const {
    return (static_cast<long>(queue_.size()) + kSpanBlock - 1) / kSpanBlock;
  }

  // After the last add of an evaluation: the spans' weights over this candidate set, in
  // blocks of kSpanBlock spans (over a team on a large net when one is available).
  // Called lazily by reaction(), state() and commit() otherwise (then the first call
  // must not run concurrently with another).
  void prepare() const;
  // The radial displacements (indexed by element) the reactions read for an element's
  // circumferential neighbours: the net solve's own array, so the neighbours are held at
  // their current values. Null: every neighbour is taken at the asked element's u.
  void bind_displacements(const double* u_r) { u_view_ = u_r; }
  // Distance along element e's ray to its tread point: the committed tip for an element
  // that stays in contact, else the unloaded tip (r_ref).
  double tread_point_m(int e) const {
    const auto k = static_cast<std::size_t>(e);
    return was_contact_[k] ? r_ref_ + u_commit_[k] : r_ref_;
  }

  // NodeReaction: g(u) = -e_r,z N(u), dg/du at the neighbours' bound displacements. The
  // last value per element is kept: the net solve asks again at the same u (a column's
  // next visit starts where its last ended, and the final reactions are taken there).
  // Calls for distinct elements may run concurrently (each writes only its own entry)
  // while nobody writes their neighbours' entries of the bound displacements (colour the
  // net's columns so that neighbouring columns are not relaxed at the same time).
  double reaction(int e, double u_m, double& dg_du) const override;

  // After the solve, for element e in contact with radial displacement u (means are
  // weighted by e's shares W_e A_c of its loaded columns):
  struct ElementState {
    double normal_N = 0.0;  // vertical normal force
    double dN_ds = 0.0;     // (N/m) its slope against a uniform sinkage of its columns
    // (N/m) D_ef = sum_c W_e W_f dp_c/ds A_c for f = e and its circumferential
    // neighbours (i - 1, j) and (i + 1, j): dN_e/du_f = -D_ef dH_du(f).
    double dN_ds_self = 0.0, dN_ds_prev = 0.0, dN_ds_next = 0.0;
    double sinkage_m = 0.0;        // mean sinkage below the undisturbed surface
    double pressure_Pa = 0.0;      // normal force over the element's share of the area
    double shear_disp_m = 0.0;     // mean j of this evaluation
    double shear_limit_N = 0.0;    // Janosi-Hanamoto limit
    double shear_dlimit_dN = 0.0;  // its slope against N
    double shear_dlimit_dj = 0.0;  // (N/m) its slope against j
    double loaded_area_m2 = 0.0;   // share of the area carrying the full viscous term
    double contact_area_m2 = 0.0;  // share of the area with positive pressure
  };
  ElementState state(int e, double u_m) const;
  double e_rz(int e) const { return erz_[static_cast<std::size_t>(e)]; }
  double damping_Pa_s_per_m() const { return grid_.params().damping_Pa_s_per_m; }
  // Viscous pressure of candidate e in this evaluation (Pa): R max(0, -v_z), v_z the
  // sinking speed of its tip point; 0 while that point rises.
  double viscous_pressure_Pa(int e) const { return pd_[static_cast<std::size_t>(e)]; }
  // The tread plane's height H(u) (relative to its reference point) and its slope: the
  // plane lies at H(u) + sigma . (xy - ref), dH/du = dH_du(e); dH/dq from plane_slope.
  double plane_height_m(int e, double u_m) const {
    const auto k = static_cast<std::size_t>(e);
    return h0_[k] + u_m * hu_[k];
  }
  double dH_du(int e) const { return hu_[static_cast<std::size_t>(e)]; }
  Eigen::Vector2d plane_slope(int e) const {
    const auto k = static_cast<std::size_t>(e);
    return Eigen::Vector2d(sx_[k], sy_[k]);
  }
  // The circumferential neighbours of element e: (i - 1, j) and (i + 1, j).
  int prev_element(int e) const;
  int next_element(int e) const;
  // One column of a span in this evaluation: its two elements (a = (i, j), b = (i + 1, j))
  // and their weights after renormalisation (w_a + w_b = 1, or both 0 when neither has a
  // plane).
  struct ColumnShare {
    long ix, iy;
    int a, b;
    double w_a, w_b, area_m2;
  };
  std::vector<ColumnShare> column_shares() const;

  // Commits the accepted step: `contact` lists the contact elements, u_r the radial
  // displacements of every element (indexed by element), patch_b_m the smaller patch
  // dimension. The loaded columns' new states are found per block of kSpanBlock spans
  // (over a team on a large net: each column lies in one span, so each is found once),
  // then applied serially in span order (applying allocates tiles and heaps berms).
  void commit(const std::vector<int>& contact, const double* u_r, double patch_b_m);

  std::size_t state_bytes() const;

 private:
  std::size_t blocks_bytes() const;
  // Neighbouring columns of a span across the tread with the same undisturbed height,
  // weight, plastic sinkage and j share one pressure evaluation (rows across a level
  // tread). s_elastic_m: below it the column law is on its elastic branch (no pow
  // needed, terrain::elastic_limit_m). (x_m, y_m): the first column's centre.
  struct Group {
    double z0_m, x_m, y_m, w_a, s_plastic_m, j_m, area_m2, s_elastic_m;
    int col_begin, col_count;
  };
  struct Column {
    long ix, iy;
    terrain::SoilCell* cell;  // its state when it was ever loaded (tiles never move), else null
    double area_m2;           // under the tread (a fraction of the cell at the tread's edges)
  };
  // A group's sinkage s = z_m - k_a u_a - k_b u_b in this evaluation (prepare()).
  struct GroupTerms {
    double z_m, w_a, w_b, k_a, k_b;
  };
  // One group's pressures for element e's share (viscous term of e's tip).
  struct Share {
    double p_Pa, dp_ds, total_Pa, dtotal_ds;
    bool on, ramp;
  };
  // keep: store the column law in the group's cache (the reactions: called for
  // circumferential neighbours never at once); otherwise the cache is only read (state():
  // any elements at once, while no reaction runs).
  Share share_at(std::size_t g, double s_m, double pd_Pa, bool keep = true) const;
  // Per group: the column law at the last s asked (NaN: none since prepare()).
  struct GroupPressure {
    double s_m;
    terrain::ColumnPressure c;
  };
  mutable std::vector<GroupPressure> group_p_;
  const BeamTyreParams p_;
  terrain::SoilGrid& grid_;
  double r_ref_, h_c_, h_l_, cell_area_;
  double dtheta_;  // 2 pi / N_c: the angle between adjacent elements' rays
  double tan_phi_;
  double b_m_;  // Bekker's b: smaller patch dimension of the last accepted step
  double k_;    // Bekker k = k_c / b + k_phi at b_m_
  double dt_ = 0.0;
  const double* u_view_ = nullptr;

  // Per element (N): prepared for candidates of this evaluation.
  std::vector<double> erz_, pd_, vt_;
  std::vector<double> h0_, hu_;            // plane height H(0) and dH/du
  std::vector<double> sx_, sy_, rx_, ry_;  // plane slope, reference point (fixed per step)
  std::vector<std::uint8_t> cand_flag_;    // a candidate of this evaluation
  // Per span (keyed by its element a): its groups.
  std::vector<int> grp_begin_, grp_count_;
  // reaction()'s last u, neighbours' u, g and dg/du per element (u NaN: none since add()).
  mutable std::vector<double> memo_u_, memo_up_, memo_un_, memo_g_, memo_dg_;
  // Committed per element.
  std::vector<double> u_commit_;
  std::vector<std::uint8_t> was_contact_;
  // Slopes and spans built since the last commit (epoch_) are reused.
  std::vector<std::uint32_t> built_epoch_, span_epoch_;
  std::uint32_t epoch_ = 1;
  bool stale_ = true;
  mutable bool dirty_ = true;  // candidates added since the last prepare()
  std::vector<int> committed_list_;
  std::vector<int> cands_;
  std::vector<int> spans_;  // the spans built this step (by element a)
  std::vector<Group> groups_;
  mutable std::vector<GroupTerms> terms_;
  std::vector<Column> columns_;
  // Columns loaded at the last commit (their j is reset if not loaded at the next).
  std::vector<std::pair<long, long>> loaded_;
  std::vector<terrain::SoilCell*> loaded_cells_;  // the same columns' states
  struct Update {
    long ix, iy;
    terrain::SoilCell* cell;  // null: never loaded before (touch() allocates it)
    double target_m, s_m, p_Pa, j_m;
  };
  // One block of build_spans: the groups and columns of its spans (indexed from the
  // block's start until they join groups_ and columns_ at group_at, column_at), its
  // scratch.
  struct SpanBlock {
    std::vector<Group> groups;
    std::vector<Column> columns;
    terrain::SoilGrid::Patch patch;  // build_span scratch: the box's tiles
    std::vector<double> z_row;       // build_span scratch: a row's undisturbed heights
    std::size_t group_at = 0, column_at = 0;
  };
  // A queued span: a = (i, j) and the frame of the element that builds it (the caller's,
  // alive until build_spans).
  struct SpanTask {
    int a;
    const SoilElementGeom* g;
  };
  std::vector<SpanTask> queue_;                  // spans listed in this batch
  std::vector<SpanBlock> span_blocks_;           // build_spans' blocks (kept: their storage)
  std::vector<std::vector<Update>> updates_;     // commit scratch, per block of spans
  bool big_;                                     // the net reaches parallel_min_elements
  terrain::SoilBulldozer bulldozer_;             // with [soil] bulldozing: berms around the contact
  std::vector<std::pair<long, long>> released_;  // bulldozing: the previous step's contact
  // Element e's plane slope and reference point from its (reference) frame.
  void build_slope(const SoilElementGeom& g);
  // Whether g's frame can build a span (its ray faced the ground at the committed pose).
  static bool frames_span(const SoilElementGeom& g);
  // The span of a = (i, j) between a's and (i + 1, j)'s rays, from the frame of g's
  // element (a or its successor b; frames_span(g)), appended to groups and columns
  // (blk: the scratch).
  void build_span(int a, const SoilElementGeom& g, std::vector<Group>& groups,
                  std::vector<Column>& columns, SpanBlock& blk);
  // The terms of span block b's groups (prepare) and the updates of its loaded columns
  // (commit, into updates_[b]).
  void prepare_block(long b) const;
  void column_updates(long b, const double* u_r);
  long span_block_count() const {
    return (static_cast<long>(spans_.size()) + kSpanBlock - 1) / kSpanBlock;
  }
  // Accumulates element e's share of its two spans at u (neighbours from u_view_).
  template <class F>
  void for_each_share(int e, double u_m, F&& f) const;
};

}  // namespace bt::beamtire
