# The first 60 m of nsl, fixed-omega0: speed of three drivelines and the soil under FL.
# Called by drive-figures.sh with data and out set.
set terminal pngcairo size 1000,720 font ",10"
set output out
set datafile separator ","
set multiplot layout 2,1
set grid
set key outside right
set xrange [10:60]
set ylabel "V_x [m/s]"
set title "nsl, fixed-omega0: vehicle speed (the same ground for every driveline)"
plot for [d in "open locked vds-oracle"] data using "s_m":(strcol(1) eq d ? column("V_x_m_s") : NaN) with lines lw 1.5 title d
set title "peak friction under each front wheel (independent processes, correlation length 1 m)"
set ylabel "mu_{px} [-]"
set xlabel "distance of the rear axle along the course [m]"
plot data using "s_m":(strcol(1) eq "open" ? column("FL_mu_px") : NaN) with lines lw 1.2 title "FL", \
     data using "s_m":(strcol(1) eq "open" ? column("FR_mu_px") : NaN) with lines lw 1.2 title "FR"
unset multiplot
