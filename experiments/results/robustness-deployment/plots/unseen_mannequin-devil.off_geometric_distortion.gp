set terminal png size 800,500 font ',11'
set output '/tmp/tmp.ZhKhv3Aeia/plots/unseen_mannequin-devil.off_geometric_distortion.png'
set title 'MRMS (% of bbox diagonal) against strength: unseen/mannequin-devil.off (geometric calibration)'
set xlabel 'strength (alpha)'
set ylabel 'MRMS (% of bbox diagonal)'
set logscale x
set grid
set key outside right
plot '/tmp/tmp.ZhKhv3Aeia/plots/unseen_mannequin-devil.off_geometric_distortion.dat' index 0 with points pt 7 title 'surface-private', '/tmp/tmp.ZhKhv3Aeia/plots/unseen_mannequin-devil.off_geometric_distortion.dat' index 1 with points pt 7 title 'geodesic-robust', 0.02 with lines dt 2 lc rgb 'gray' title 'budget'
