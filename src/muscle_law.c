/* muscle_law.c: the registry of muscle laws (see muscle_law.h). Generated from MUSCLE_LAW_LIST,
 * so the table, the enum, MuscleDef's params fields and MuscleState's state union cannot
 * disagree; muscle_law_check() catches what the compiler cannot (a hook left NULL). */
#include "muscle_law.h"

#include <stdio.h>
#include <string.h>

typedef struct {
    const MuscleLawClass *cls;
    size_t params_size;   /* sizeof the list's params type */
    size_t state_size;    /* sizeof the list's state type */
    const char *field;    /* the list's field name (must equal the class's section) */
    const char *name;     /* the list's scene name (must equal the class's name) */
    const SchemaSection *schema; /* the law file's exported table (must be the class's) */
} MuscleLawEntry;

#define MUSCLE_LAW_ENTRY_(E, n, f, P, S, c) [E] = {&c, sizeof(P), sizeof(S), #f, n, &f##_params_schema},
static const MuscleLawEntry law_table[] = {MUSCLE_LAW_LIST(MUSCLE_LAW_ENTRY_)};
#undef MUSCLE_LAW_ENTRY_

#define MUSCLE_LAW_NAME_(E, n, f, P, S, c) [E] = n,
const char *const muscle_law_names[MUSCLE_LAW_COUNT] = {MUSCLE_LAW_LIST(MUSCLE_LAW_NAME_)};
#undef MUSCLE_LAW_NAME_

_Static_assert(sizeof law_table / sizeof law_table[0] == MUSCLE_LAW_COUNT,
               "one registry entry per MuscleLaw");

const MuscleLawClass *muscle_law_class(int law) {
    return law >= 0 && law < MUSCLE_LAW_COUNT ? law_table[law].cls : NULL;
}

int muscle_law_find(const char *name) {
    for (int i = 0; i < MUSCLE_LAW_COUNT; i++)
        if (law_table[i].cls && law_table[i].cls->name && strcmp(law_table[i].cls->name, name) == 0) return i;
    return -1;
}

/* every key of a schema section lies inside the struct of `size` bytes */
static int check_schema(const SchemaSection *sec, size_t size, const char *law, char *msg, size_t n) {
    for (int k = 0; k < sec->nkeys; k++) {
        const SchemaKey *key = &sec->keys[k];
        size_t width = key->type == SCHEMA_NUMBER ? sizeof(double) : sizeof(int);
        if (!key->name || !key->help) {
            snprintf(msg, n, "muscle law '%s': schema key %d of %s has no name or help", law, k, sec->name);
            return 1;
        }
        if (key->type == SCHEMA_SECTION) {
            if (!key->sub || check_schema(key->sub, size - key->offset, law, msg, n)) {
                if (!key->sub) snprintf(msg, n, "muscle law '%s': section key '%s' has no sub-schema", law, key->name);
                return 1;
            }
            continue;
        }
        if (key->type != SCHEMA_NUMBER && key->type != SCHEMA_BOOL && key->type != SCHEMA_INT &&
            key->type != SCHEMA_ENUM) {
            snprintf(msg, n, "muscle law '%s': key '%s': only number, int, bool, enum and section keys are read", law,
                     key->name);
            return 1;
        }
        if (key->offset + width > size) {
            snprintf(msg, n, "muscle law '%s': key '%s' lies outside its params struct", law, key->name);
            return 1;
        }
    }
    return 0;
}

int muscle_law_check_class(const MuscleLawClass *c, char *msg, size_t n) {
    const char *nm = c && c->name ? c->name : "?";
    const char *missing = !c ? "class" : !c->name ? "name" : !c->section ? "section" : !c->params_schema ? "params_schema"
                          : !c->defaults ? "defaults" : !c->init ? "init" : !c->step ? "step"
                          : !c->drive_for ? "drive_for" : !c->capacity ? "capacity" : !c->max_force ? "max_force" : NULL;
    if (missing) {
        snprintf(msg, n, "muscle law '%s': no %s", nm, missing);
        return 1;
    }
    if (c->drive != MUSCLE_DRIVE_VOLTAGE && c->drive != MUSCLE_DRIVE_EXCITATION) {
        snprintf(msg, n, "muscle law '%s': unknown drive %d", nm, (int)c->drive);
        return 1;
    }
    if (c->params_size == 0 || c->state_size == 0) {
        snprintf(msg, n, "muscle law '%s': params_size or state_size is 0", nm);
        return 1;
    }
    return check_schema(c->params_schema, c->params_size, nm, msg, n);
}

int muscle_law_check(char *msg, size_t n) {
    for (int i = 0; i < MUSCLE_LAW_COUNT; i++) {
        const MuscleLawEntry *e = &law_table[i];
        const MuscleLawClass *c = e->cls;
        if (muscle_law_check_class(c, msg, n)) return 1;
        if (strcmp(c->section, e->field) != 0) {
            snprintf(msg, n, "muscle law '%s': section '%s' differs from its MUSCLE_LAW_LIST field '%s'", c->name,
                     c->section, e->field);
            return 1;
        }
        if (strcmp(c->name, e->name) != 0 || c->params_schema != e->schema) {
            snprintf(msg, n, "muscle law '%s': its name or parameter table differs from MUSCLE_LAW_LIST's ('%s', %s_params_schema)",
                     c->name, e->name, e->field);
            return 1;
        }
        if (c->params_size != e->params_size || c->state_size != e->state_size) {
            snprintf(msg, n, "muscle law '%s': params/state sizes differ from MUSCLE_LAW_LIST's types", c->name);
            return 1;
        }
        for (int j = 0; j < i; j++)
            if (strcmp(law_table[j].cls->name, c->name) == 0) {
                snprintf(msg, n, "muscle law name '%s' is used twice", c->name);
                return 1;
            }
    }
    return 0;
}
