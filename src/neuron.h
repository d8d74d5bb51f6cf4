/* neuron: AnimatLab non-spiking integrate-and-fire neuron, pure functions; equations and
 * sources in neuron.c. Not a muscle law: it drives muscles through their voltage input. */
#ifndef ELBOW_NEURON_H
#define ELBOW_NEURON_H


/* AnimatLab integrate-and-fire module step, s (the simulator may substep a muscle step) */
#define NEURON_DEFAULT_DT_S 0.0002

typedef struct {
    double rest_potential_mV; /* V_rest, mV (arm-tutorial motor neuron: -100) */
    double time_constant_ms;  /* membrane time constant tau, ms (arm tutorial: 100) */
    double relative_size;     /* relative size; input resistance is 1 MOhm / size, dimensionless */
    double threshold_mV;      /* absolute spike threshold, mV (+50: never reached; not modelled) */
} NeuronParams;

typedef struct {
    double E_mV; /* E = V - V_rest, mV */
} NeuronState;

/* arm-tutorial "SB MN"/"ST MN": V_rest -100 mV, tau 100 ms, size 1, threshold +50 mV */
NeuronParams neuron_default_params(void);
/* rest: E = 0 */
NeuronState neuron_init_state(void);
/* exact step for constant current over dt: E <- E e^{-dt/tau} + (I/size)(1 - e^{-dt/tau});
 * I in nA, dt in s. Returns the new membrane voltage, V. */
double neuron_step(const NeuronParams *p, NeuronState *s, double current_nA, double dt_s);
/* the decay factor exp(-dt/tau) of one step of dt > 0 [s] (unused for tau <= 0): constant for a
 * fixed step, so the simulator computes it once per neuron (sim_create) */
double neuron_decay(const NeuronParams *p, double dt_s);
/* neuron_step for a step of dt > 0 given by its decay factor (neuron_decay): bit for bit the same
 * result, without the exp */
double neuron_step_decay(const NeuronParams *p, NeuronState *s, double current_nA, double decay);
/* absolute membrane potential V_rest + E, mV */
double neuron_potential_mV(const NeuronParams *p, const NeuronState *s);
/* membrane voltage (V_rest + E)/1000, V: what the identity adapter writes into ST() */
double neuron_membrane_voltage(const NeuronParams *p, const NeuronState *s);
/* steady state V_rest + I R with R = 1 MOhm / size, mV */
double neuron_steady_potential_mV(const NeuronParams *p, double current_nA);
/* nonzero when V >= threshold, i.e. the non-spiking assumption is violated */
int neuron_above_threshold(const NeuronParams *p, const NeuronState *s);

#endif
