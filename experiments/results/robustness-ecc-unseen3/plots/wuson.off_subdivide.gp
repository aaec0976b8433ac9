set terminal png size 800,500 font ',11'
set output '/tmp/tmp.yxbiQMlNos/plots/wuson.off_subdivide.png'
set title 'BER against subdivide level: wuson.off'
set xlabel 'scheme: midpoint, loop or sqrt3'
set ylabel 'BER (mean over 20 trial(s))'
set yrange [0:0.6]
set grid
set key outside right
set xtics ('midpoint' 0, 'sqrt3' 1, 'loop' 2)
plot '/tmp/tmp.yxbiQMlNos/plots/wuson.off_subdivide.dat' index 0 with linespoints lw 2 title 'surface-private (geometric)', '/tmp/tmp.yxbiQMlNos/plots/wuson.off_subdivide.dat' index 1 with linespoints lw 2 title 'surface-private (perceptual)'
