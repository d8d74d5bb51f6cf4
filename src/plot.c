/* plot: to be written */
typedef int elbow_plot_placeholder_;
