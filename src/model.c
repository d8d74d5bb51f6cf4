/* model: to be written */
typedef int elbow_model_placeholder_;
