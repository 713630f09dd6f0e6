/* The run's output files: timeseries.csv (one row per control tick) and
 * shapes.csv (cable node positions at each snapshot). A row (and a whole
 * snapshot) is formatted into memory and handed to the kernel with one
 * checked write: a write that fails part-way (a full disk) is cut back to the
 * last complete row, so the files hold whole rows or nothing, whenever the
 * run stops. */
#ifndef CABLESIM_RUNLOG_H
#define CABLESIM_RUNLOG_H

#include <stddef.h>

#define CS_TIMESERIES_HEADER                                                                                 \
    "t_s,scope_m,scope_cmd_m,tension_n,tension_cmd_n,payout_rate_mps,payout_rate_cmd_mps,ship_x_m,ship_"     \
    "speed_"                                                                                                 \
    "mps,uuv_x_m,uuv_y_m,uuv_z_m,uuv_speed_mps,vehicle_speed_cmd_mps,constraint_error_m,lambda_iterations,"  \
    "mode,status,ship_y_m,ship_heading_deg,uuv_heading_deg,cross_track_m,tow_x_m,tow_y_m,tow_z_m,"           \
    "wave_elevation_m,tow_tension_n"
/* after them, an elastic cable's run only (the inextensible files keep their bytes) */
#define CS_TIMESERIES_ELASTIC_COLUMNS ",stretched_length_m"
/* appended when the run's controller has its tension mode configured
 * ([controller] tension_mode = 1): the drive's command and the second
 * status word (firmware/README.md, "At sea"); other runs keep their bytes */
#define CS_TIMESERIES_DRIVE_HEADER ",sheave_tension_cmd_n,drive_tension_mode,status_ext"
#define CS_SHAPES_HEADER "t_s,node,x_m,y_m,z_m"

typedef struct {
    double t_s;
    double scope_m, scope_cmd_m;
    double tension_n, tension_cmd_n;
    double payout_rate_mps, payout_rate_cmd_mps;
    double ship_x_m, ship_speed_mps;
    double uuv_x_m, uuv_y_m, uuv_z_m, uuv_speed_mps;
    double vehicle_speed_cmd_mps;
    double constraint_error_m;
    int lambda_iterations;
    int mode;
    unsigned status;
    /* 3-D (after the planar columns, whose bytes they never change) */
    double ship_y_m, ship_heading_deg, uuv_heading_deg;
    double cross_track_m;             /* the vehicle from its commanded track, + to port */
    double tow_x_m, tow_y_m, tow_z_m; /* the tow point, wave motion included */
    double wave_elevation_m;          /* the sea at the ship's reference point */
    double tow_tension_n;             /* |force of the ship on the cable| at the tow point */
    double stretched_length_m;        /* the cable's stretched length (elastic: its own column) */
    /* the drive's columns (CS_TIMESERIES_DRIVE_HEADER) */
    double sheave_tension_cmd_n;
    int drive_tension_mode;
    unsigned status_ext;
} cs_row_t;

typedef struct {
    int fd;
    long long good_bytes; /* end of the last complete row */
    char path[4200];
} cs_csv_t;

typedef struct {
    cs_csv_t timeseries, shapes;
    unsigned columns; /* CS_RUNLOG_COLS_*: the optional columns the rows carry */
    char *buf;        /* one snapshot's rows */
    size_t buf_len;
    char err[4400]; /* "PATH: cannot write: errno text" of the last failure */
} cs_runlog_t;

/* The optional column groups, after the contract's columns in this order:
 * an elastic cable's (CS_TIMESERIES_ELASTIC_COLUMNS), then the drive's when
 * the controller has its tension mode (CS_TIMESERIES_DRIVE_HEADER). A run
 * with neither keeps the bytes it always had. */
enum { CS_RUNLOG_COLS_ELASTIC = 1u, CS_RUNLOG_COLS_DRIVE = 2u };
/* Creates dir (and its parents) if needed and both files with their headers. */
int cs_runlog_open(cs_runlog_t *log, const char *dir, unsigned columns, char *err, size_t err_len);
/* 0 ok, -1 on a write error (message with the path in log->err, errno kept). */
int cs_runlog_row(cs_runlog_t *log, const cs_row_t *row);
int cs_runlog_shape(cs_runlog_t *log, double t_s, int n_nodes, const double *node_pos_m);
/* Closes both; -1 if anything failed to reach the disk (log->err). */
int cs_runlog_close(cs_runlog_t *log);

/* mkdir -p. 0 ok, -1 with errno set. */
int cs_mkdir_p(const char *dir);

#endif
