/* beadmill report pages: report.html, one static page per run folder and per
 * study folder that any browser opens from the file system.
 *
 * A run's page: the case's key settings (from summary.json and config.yaml),
 * the figures of the measured window with their standard errors, the
 * collision rates and E_w by kind, the share of E_w above energy thresholds,
 * whether the run is steady (a warning box when it did not finish or is not
 * steady), every picture in the folder (PNG, SVG, ...) with a caption, and
 * links to the data files there.
 * A study's page: the study table (study.csv), each condition linking to its
 * run's report.html, the study's plots and its files.
 *
 * The page loads nothing from the network and runs no script (its
 * Content-Security-Policy allows none): the style is inline, pictures and
 * links are relative file names in the folder. Every text taken from a case
 * or a data file is HTML-escaped, every link percent-encoded, so a case
 * cannot put markup into the page. Whole files (report.html.tmp renamed). */
#ifndef BEADMILL_REPORT_H
#define BEADMILL_REPORT_H

#include "beadmill/export.h"

#include "beadmill/errors.h"

#ifdef __cplusplus
extern "C" {
#endif
BM_API_BEGIN

/* DIR/report.html of the run folder dir, from the files there now (a folder
 * without summary.json gets a page that says so). BM_OK, or BM_ERR_IO when
 * the page cannot be written. */
bm_error_code bm_report_run(const char *dir, bm_error *err);

/* DIR/report.html of the study folder dir (study.csv, study.json, the
 * plots). BM_OK, or BM_ERR_IO. */
bm_error_code bm_report_study(const char *dir, bm_error *err);

/* The page of a finished folder, whichever it is (what `beadmill plot DIR`
 * calls): a study folder (study.csv or study.json there) gets the study's
 * page and every condition folder with a summary.json its run page; any
 * other folder a run page. BM_OK, or the error of the page that failed. */
bm_error_code bm_report_folder(const char *dir, bm_error *err);

BM_API_END
#ifdef __cplusplus
}
#endif

#endif
