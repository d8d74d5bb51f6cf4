/* schema: the one description of every scene key (name, type, unit, default, range, allowed
 * values, one line of help), per scene section. Reading, validation, defaults, the
 * resolved-scene writer and the README's scene reference are all driven by these tables
 * (scene_schema.c); only the readers of SCHEMA_CUSTOM keys in scene.c name their keys again.
 * Machinery: schema.c (defaults, writer, struct checks, reference; no parser) and
 * schema_read.c (a position-carrying YAML tree -> struct).
 *
 * A section is a YAML mapping whose keys fill one C struct: each SchemaKey names a field by
 * its offset. Values in the file are in the key's unit (degrees for keys ending in _deg, mV
 * for _mV, ...); the stored value is file value x `scale` (1 when scale is 0), so the model
 * stays SI. Ranges are checked in file units. */
#ifndef ELBOW_SCHEMA_H
#define ELBOW_SCHEMA_H

#include <stddef.h>
#include <stdio.h>

#include "errors.h"

typedef enum {
    SCHEMA_NUMBER = 0, /* double */
    SCHEMA_INT,        /* int */
    SCHEMA_BOOL,       /* int, 0 or 1 (YAML true/false) */
    SCHEMA_VEC,        /* double[count] */
    SCHEMA_ENUM,       /* int: index into values[] */
    SCHEMA_STRING,     /* char[count] */
    SCHEMA_REF,        /* int: index of a named object (body, neuron, muscle), -1 = none */
    SCHEMA_SECTION,    /* nested mapping described by `sub` (the struct at `offset`) */
    SCHEMA_CUSTOM      /* read and written by the section's own functions (lists, tables) */
} SchemaType;

/* flags */
#define SCHEMA_LO_OPEN 0x1u    /* lower bound excluded */
#define SCHEMA_HI_OPEN 0x2u    /* upper bound excluded */
#define SCHEMA_REQUIRED 0x4u   /* the key must be present */
#define SCHEMA_NO_RANGE 0x8u   /* any finite value */
#define SCHEMA_OPTIONAL 0x10u  /* no default: absent means "not set" (documented in help) */
#define SCHEMA_SET_FLAG 0x20u  /* when the key is given, 1 is stored in the int at set_offset;
                                  the writer omits the key while that int is 0 */
#define SCHEMA_NAMED 0x40u     /* SCHEMA_CUSTOM: a mapping of named `sub` objects (docs) */
#define SCHEMA_LIST 0x80u      /* SCHEMA_CUSTOM: a list of `sub` objects (docs) */
#define SCHEMA_IN_DEFAULTS 0x100u /* also allowed in model.muscle_defaults */
#define SCHEMA_DOC_ONLY 0x200u /* documented, but consumed before the schema walk (include) */
#define SCHEMA_AUTO 0x400u     /* SCHEMA_NUMBER: also takes the word `auto`, which stores 1 in the int
                                  at set_offset and leaves the number for the model to fill (a
                                  number stores 0 there); the writer writes the number */

struct SchemaSection;

typedef struct SchemaKey {
    const char *name;          /* YAML key */
    SchemaType type;
    size_t offset;             /* offsetof(the section's struct, field) */
    int count;                 /* SCHEMA_VEC: components; SCHEMA_STRING: buffer size */
    const char *unit;          /* file unit as shown to users ("" = dimensionless) */
    double scale;              /* stored = file value x scale (0 means 1) */
    double def[6];             /* default in file units (SCHEMA_VEC: per component) */
    double lo, hi;             /* allowed range in file units (see flags) */
    unsigned flags;
    const char *const *values; /* SCHEMA_ENUM: allowed names, index = stored value */
    int nvalues;
    const struct SchemaSection *sub; /* SCHEMA_SECTION */
    const char *help;          /* one line for errors, `elbowsim schema` and the README */
    /* additions (after the contract above) */
    const char *def_text;      /* SCHEMA_STRING default; else, if set, the documented default */
    size_t set_offset;         /* SCHEMA_SET_FLAG: offsetof the int "key was given" */
    const char *doc_range;     /* documented range / values when not derivable (lists, lo < hi) */
    SchemaType value_type;     /* SCHEMA_CUSTOM: the type schema_read_value reads its value as
                                  (e.g. a number that fills no field); SCHEMA_CUSTOM = none */
} SchemaKey;

typedef struct SchemaSection {
    const char *name;          /* dotted path as documented, e.g. "model.muscles.*.hill_flv" */
    const SchemaKey *keys;
    int nkeys;
    const char *help;          /* one line */
} SchemaSection;

/* ------------------------------------------------------------------ machinery --- */
/* SchemaType SCHEMA_REF keys name the kind of object in `unit` ("body", "neuron"). */

/* fills every key's default (file units x scale) into obj; recurses into sections */
void schema_defaults(const SchemaSection *s, void *obj);
/* the key of section s named name (NULL if none) */
const SchemaKey *schema_find(const SchemaSection *s, const char *name);

/* stored value <-> file value (x scale; divisions by a whole 1/scale are exact-rounded) */
double schema_to_stored(const SchemaKey *k, double file_value);
double schema_to_file(const SchemaKey *k, double stored);
/* helpers shared by reading, checking and the docs */
int schema_has_range(const SchemaKey *k);             /* lo..hi apply */
int schema_in_range(const SchemaKey *k, double v);    /* finite and within lo..hi (file units) */
void schema_range_text(const SchemaKey *k, char *out, size_t n); /* "a number in (0, 30000] kg/m^3" */
void schema_list_names(const char *const *names, int n, char *out, size_t size); /* "a, b, c" */
/* shortest text that reads back to exactly v ("1000001", "0.1", "-40") */
void schema_format_double(double v, char *out, size_t n);
/* a YAML double-quoted scalar: quotes, backslashes, control and line-break characters escaped */
void schema_write_string(FILE *f, const char *s);

/* writer hooks (all optional) */
typedef struct {
    void *ctx;
    const char *(*ref_name)(void *ctx, const SchemaKey *k, int index);
    /* nonzero: leave key k of obj out of the file */
    int (*omit)(void *ctx, const SchemaSection *s, const SchemaKey *k, const void *obj);
    /* writes the value of a SCHEMA_CUSTOM key (the text after "key:", newline included) */
    int (*custom)(void *ctx, FILE *f, const SchemaSection *s, const SchemaKey *k, const void *obj,
                  int indent);
} SchemaWriter;

/* writes obj as a block mapping at `indent` spaces; dash: the first key starts a list item */
int schema_write(FILE *f, const SchemaSection *s, const void *obj, int indent, int dash,
                 const SchemaWriter *wr);
/* checks an in-memory struct against the table (finite, in range, enum index valid):
 * "prefix.key: expected ..., got ..." */
int schema_check_struct(const SchemaSection *s, const void *obj, const char *prefix,
                        ElbowError *err);
/* the scene reference, from `root` down: a markdown table, or plain text */
void schema_markdown(FILE *f, const SchemaSection *root);
void schema_text(FILE *f, const SchemaSection *root);

#endif
