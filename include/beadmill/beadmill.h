/* beadmill: Discrete Element simulation of the grinding beads in a wet bead mill.
 *
 * The umbrella header: every public header of the library. Include it, or
 * only the concept headers a file needs (each includes what it uses):
 *
 *   errors.h      error codes and messages, version stamps
 *   definition.h  bm_sim_def, what a run is made from, and its defaults
 *   sim.h         the simulation: create, step, free, the const accessors
 *   statistics.h  collision events, records, spectra, time-series rows, E_w
 *   checkpoint.h  the whole state in a file, and a run made from one
 *   geometry.h    the mill's frame, free volume, triangle surface, STL/VTP
 *   case.h        YAML case files in, effective configuration out
 *   output.h      summary.json, timeseries.csv, spectra.csv, streams
 *   vtk.h         ParaView files: bead frames, surfaces, grids, collections
 *   probes.h      time-averaged bead velocities along lines, in boxes, fields
 *   plot.h        PNG line plots and bead views
 *   pictures.h    a run's pictures (views and plots)
 *   report.h      report.html: a static page per run and per study
 *   kinetics.h    grinding kinetics: K_p fits, K_p(E_w), predictions
 *   run.h         a case run into a folder, settled beds, the other commands
 *
 * Units are SI everywhere (m, s, kg, N, Pa, rad) unless a name says
 * otherwise. The simulation is an opaque handle built from a definition
 * struct that starts from bm_sim_def_default(); bead data is read through
 * const accessors. The library never prints and never exits: errors come
 * back as codes with a message in a bm_error. */
#ifndef BEADMILL_BEADMILL_H
#define BEADMILL_BEADMILL_H

#include "beadmill/errors.h"
#include "beadmill/definition.h"
#include "beadmill/statistics.h"
#include "beadmill/sim.h"
#include "beadmill/checkpoint.h"
#include "beadmill/geometry.h"
#include "beadmill/case.h"
#include "beadmill/output.h"
#include "beadmill/vtk.h"
#include "beadmill/probes.h"
#include "beadmill/plot.h"
#include "beadmill/pictures.h"
#include "beadmill/report.h"
#include "beadmill/kinetics.h"
#include "beadmill/run.h"
#include "beadmill/study.h"

#endif
