/* The columns of a run's time series (timeseries.csv's header, timeseries.h5's datasets):
 * described once by output.c's output_columns(). */
#ifndef ELBOW_OUTPUT_COLUMNS_H
#define ELBOW_OUTPUT_COLUMNS_H

/* the column groups of a time series: timeseries.h5 holds one dataset per group, named so */
typedef enum {
    OUTPUT_GROUP_TIME = 0,  /* time_s */
    OUTPUT_GROUP_JOINT,     /* flexion, pronation, their rates, forearm elevation */
    OUTPUT_GROUP_RESIDUALS, /* eqs. 3-6 */
    OUTPUT_GROUP_LOADS,     /* 3 per load */
    OUTPUT_GROUP_MUSCLES,   /* 7 per muscle */
    OUTPUT_GROUP_ENERGY,    /* kinetic, potential, work in, balance */
    OUTPUT_GROUP_REACTIONS, /* joint reactions, stop moments, humeroradial share */
    OUTPUT_GROUP_COUNT
} OutputGroup;
/* "time", "joint", "residuals", "loads", "muscles", "energy", "reactions" */
extern const char *const output_group_names[OUTPUT_GROUP_COUNT];

/* one column of the time series: its name (with its unit, as timeseries.csv's header spells
 * it), its group and its unit alone ("1" for a pure number). Every value is written in the
 * shortest text that reads back as the same double (numfmt.h) */
#define OUTPUT_COLUMN_NAME_MAX 96
typedef struct {
    char name[OUTPUT_COLUMN_NAME_MAX];
    OutputGroup group;
    const char *unit; /* "deg", "m/s", "N m", "1", ... */
} OutputColumn;

#endif
