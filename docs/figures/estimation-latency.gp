# The latency sweep of docs/estimation.md: energy per km of the estimated VDS at each
# sense-to-actuate latency, tcs at its response times, speed 3.5 m/s held. Called by
# estimation-figures.sh with nsl, mud and out set (rows: latency, is_tcs, Wh/km, slip W).
set terminal pngcairo size 1000,420 font ",10"
set output out
set multiplot layout 1,2
set grid
set xlabel "latency (vds) or response time (tcs) [ms]"
set ylabel "energy [Wh/km]"
set key top left
set xrange [-10:160]
set title "nsl, 1000 m, 3.5 m/s held"
plot nsl using ($2 == 0 ? $1 : NaN):3 with linespoints lw 2 pt 7 title "vds (estimated)", \
     nsl using ($2 == 1 ? $1 : NaN):3 with points pt 5 ps 1.5 title "tcs"
set title "mud patch, 400 m, 3.5 m/s held"
plot mud using ($2 == 0 ? $1 : NaN):3 with linespoints lw 2 pt 7 title "vds (estimated)", \
     mud using ($2 == 1 ? $1 : NaN):3 with points pt 5 ps 1.5 title "tcs"
unset multiplot
