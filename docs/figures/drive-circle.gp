# A circle of 8 m radius on nsl, fixed-omega0: wheel torques of locked and vds-oracle.
# Called by drive-figures.sh with data and out set.
set terminal pngcairo size 1000,720 font ",10"
set output out
set datafile separator ","
set multiplot layout 2,1
set grid
set key outside right
set xrange [5:20]
set ylabel "wheel torque [N m]"
set title "locked on circle:8 (the outer front wheel FR brakes at times: circulating power)"
plot for [w in "FL FR RL RR"] data using "t_s":(strcol(1) eq "locked" ? column(w."_T_N_m") : NaN) with lines lw 1.5 title w
set title "vds-oracle on circle:8 (torques follow the soil under each wheel every 10 ms; RR often at its 4000 N m limit)"
set xlabel "time [s]"
plot for [w in "FL FR RL RR"] data using "t_s":(strcol(1) eq "vds-oracle" ? column(w."_T_N_m") : NaN) with lines lw 1.5 title w
unset multiplot
