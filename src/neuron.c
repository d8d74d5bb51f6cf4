/* neuron.c: the AnimatLab non-spiking integrate-and-fire neuron (pure: no ODE, no allocation, no globals, no I/O).
 *
 * Units: SI (m, N, s, V) unless a name says otherwise; the neuron keeps AnimatLab's internal
 * mV / nA / ms. Sign convention for every velocity here: positive = lengthening.
 *
 * AnimatLab non-spiking integrate-and-fire neuron
 *
 * Source: Libraries/IntegrateFireSim/Neuron.cpp (Heitler's model); reference section 4a.
 * With E = V - V_rest (mV), I = I_ext/size (nA), G = 1 (no synapses, AHP, Ca, electrical), tau (ms):
 *
 *     E <- E exp(-G dt/tau) + (I/G)(1 - exp(-G dt/tau))          exact for constant I   (2.1)
 *     V = V_rest + E (mV),  membrane voltage = V/1000 (V)
 *     steady state V_ss = V_rest + I R, R = 1 MOhm / size (I in nA gives mV)             (2.2)
 *
 * Arm-tutorial motor neuron: V_rest -100 mV, tau 100 ms, size 1, threshold +50 mV (never reached,
 * so spiking, accommodation and AHP are not modelled; neuron_above_threshold() reports a breach).
 * 27 nA -> -73 mV, 32 nA -> -68 mV. Module step 0.2 ms (NEURON_DEFAULT_DT_S); because (2.1) is
 * exact for piecewise-constant input, the result does not depend on how a step is subdivided.
 * In AnimatLab the muscle reads the voltage written after the previous physics step (one-step lag);
 * the identity adapter copies MembraneVoltage (V) straight into ST().
 */
#include "neuron.h"

#include <math.h>

/* arm-tutorial motor neuron */
NeuronParams neuron_default_params(void) {
    NeuronParams p;
    p.rest_potential_mV = -100.0;
    p.time_constant_ms = 100.0;
    p.relative_size = 1.0;
    p.threshold_mV = 50.0;
    return p;
}

/* at rest */
NeuronState neuron_init_state(void) {
    NeuronState s;
    s.E_mV = 0.0;
    return s;
}

/* I/size in nA (= mV across 1 MOhm); a non-positive size is treated as 1 */
static double neuron_scaled_current(const NeuronParams *p, double current_nA) {
    return p->relative_size > 0.0 ? current_nA / p->relative_size : current_nA;
}

/* exp(-dt/tau) of eq. (2.1) for a step of dt_s > 0 (unused when tau <= 0: the step then jumps
 * to the steady state) */
double neuron_decay(const NeuronParams *p, double dt_s) {
    double dt_ms = dt_s * 1000.0;
    return p->time_constant_ms > 0.0 ? exp(-dt_ms / p->time_constant_ms) : 0.0;
}

/* eq. (2.1) for a step of dt > 0 given by its decay factor (neuron_decay) */
double neuron_step_decay(const NeuronParams *p, NeuronState *s, double current_nA, double decay) {
    double i = neuron_scaled_current(p, current_nA);
    if (p->time_constant_ms > 0.0) s->E_mV = s->E_mV * decay + i * (1.0 - decay);
    else s->E_mV = i;
    return neuron_membrane_voltage(p, s);
}

/* exact exponential step, eq. (2.1) with G = 1; tau <= 0 jumps to the steady state; dt <= 0
 * leaves the state as it is */
double neuron_step(const NeuronParams *p, NeuronState *s, double current_nA, double dt_s) {
    if (!(dt_s * 1000.0 > 0.0)) return neuron_membrane_voltage(p, s);
    return neuron_step_decay(p, s, current_nA, neuron_decay(p, dt_s));
}

/* V_rest + E, mV */
double neuron_potential_mV(const NeuronParams *p, const NeuronState *s) {
    return p->rest_potential_mV + s->E_mV;
}

/* MembraneVoltage in volts */
double neuron_membrane_voltage(const NeuronParams *p, const NeuronState *s) {
    return neuron_potential_mV(p, s) / 1000.0;
}

/* V_rest + I R, R = 1 MOhm / size */
double neuron_steady_potential_mV(const NeuronParams *p, double current_nA) {
    return p->rest_potential_mV + neuron_scaled_current(p, current_nA);
}

/* threshold breach check (the model does not spike) */
int neuron_above_threshold(const NeuronParams *p, const NeuronState *s) {
    return neuron_potential_mV(p, s) >= p->threshold_mV;
}
