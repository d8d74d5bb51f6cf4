/* muscle: to be written */
typedef int elbow_muscle_placeholder_;
