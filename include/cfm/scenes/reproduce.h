// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Reproductions of the thesis's reference cases (shared/spec/reference-cases.md):
// each writes report.json and report.md with one row per quantity.
#pragma once

#include <cfm/mesh/mesh.h>
#include <cfm/model/model.h>

#include <functional>
#include <string>
#include <vector>

namespace cfm::scenes
{
  struct ReportRow
  {
    std::string quantity;
    double      thesis;    ///< the thesis's number (or the formula it compares with)
    double      cfm;
    double      tolerance; ///< relative; < 0: reported only, not judged
    std::string note;
    double rel_diff() const;
    bool   pass() const;
  };

  struct Report
  {
    std::string            case_name, title;
    std::vector<ReportRow> rows;
    std::vector<std::string> notes; ///< inputs chosen where the thesis is silent, etc.
    void write(const std::string &directory) const;
    bool all_pass() const;
  };

  /// This rank's part of a model on several ranks: rank 0 gives the whole mesh
  /// (nullptr on the others; model::build_part in cfm_distributed). Collective.
  using PartBuilder = std::function<model::Model(const mesh::Mesh *whole, const model::ModelSpec &)>;

  /// R1: Mode-I plate, crack-tip interface forces against LEFM (thesis §6.1.1).
  /// On several ranks with `build_part`: the per-rank model and the distributed
  /// solve (every rank returns the same report).
  Report reproduce_r1(bool quick, const PartBuilder &build_part = {});

  /// R2: the particle generator's statistics against Table 4-1 (thesis §4.4.1);
  /// writes its domain's .geo into `directory`.
  Report reproduce_r2(const std::string &directory);

  /// R5: joints A and AB in direct shear at 0.39 and 1.47 MPa (thesis 7.3), four
  /// runs of PRM_DIRECTORY/joint_shear.prm in `directory`/runs (parallel,
  /// resumable; throws calibration::Interrupted on Ctrl-C); curves as PNG.
  Report reproduce_r5(const std::string &directory, const std::string &prm_directory, bool quick);
  /// R6: the pre-strained PMMA strip (thesis chapter 8) with RI, RD-P1..3 and
  /// RD-F1 over Table 8-4's loads, runs of PRM_DIRECTORY/pmma_strip.prm in
  /// `directory`/runs (parallel, resumable); quick: RI and RD-F1 at one load on a
  /// coarse mesh, judged on what physics fixes.
  Report reproduce_r6(const std::string &directory, const std::string &prm_directory, bool quick);
} // namespace cfm::scenes
