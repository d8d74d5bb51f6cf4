/* sim: to be written */
typedef int elbow_sim_placeholder_;
