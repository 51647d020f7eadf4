#!/usr/bin/env bash
# Issue 32: the γ_c size series of `paper_sizes` (sets gc_*, figure gamma_c_size; docs/claims.md
# "γ_c over box size"), set by set, cheapest first, into the committed store: rigidity tasks
# only, then the figure once every set is stored (scripts/paper_queue.sh with these settings).
# Usage: scripts/gamma_c_sizes.sh [BIN] [JOBS] [CONFIG] (copy BIN and CONFIG first).
STAGE=rigidity ONLY=gamma_c_size SETS="gc_tri_z32_w32 gc_tri_z36_w32 gc_mikado_z36_w5
  gc_fcc_z32_n4 gc_mikado_z36_w7 gc_fcc111_z32_n5 gc_tri_z32_w64 gc_tri_z36_w64 gc_fcc_z32_n6
  gc_fcc111_z32_n7 gc_mikado_z36_w10 gc_tri_z32_w128 gc_tri_z36_w128 gc_fcc_z32_n8 gc_fcc_z32_n10
  gc_fcc_z32_n12" exec "$(dirname "$0")/paper_queue.sh" "$@"
